#pragma once
/// Symbols of the kernel library that plugins and the CLI use. The build hides everything else.
#define MILLSIM_API __attribute__((visibility("default")))

/// For small functions of the per-contact loops, inlined by force: as calls, their result structs
/// go through memory and the partial stores stall the loads that follow (measured: a fifth of the
/// contact law's time before pair_kinematics was inlined).
#define MILLSIM_HOT_INLINE [[gnu::always_inline]] inline
