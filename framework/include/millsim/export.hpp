#pragma once
/// Symbols of the kernel library that plugins and the CLI use. The build hides everything else.
#define MILLSIM_API __attribute__((visibility("default")))
