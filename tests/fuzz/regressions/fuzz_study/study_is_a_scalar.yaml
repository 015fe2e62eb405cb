study: 5
