study: {name: x}
