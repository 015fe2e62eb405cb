#pragma once
/// Real wear from two measured plate profiles (docs/wear.md#real-wear-from-measured-profiles):
/// the earlier profile is cut like the model's 1D plate, each vertex projected
/// along its normal (the mean of its two segments' normals, with the neighbouring plates' copies at
/// the plate's ends) onto the later profile, and the area between each segment and its projection,
/// per unit length, is the segment's height loss. The profiles have no axial variation, so this
/// section is the loss of every facet of a 1D mesh's stripe (and of a 2D facet at that position).
#include <millsim/app/scene/liner.hpp>
#include <millsim/export.hpp>

#include <vector>

namespace millsim {

struct MILLSIM_API RealWear {
  std::vector<double> angle;  ///< rad, each segment's middle from the plate's start
  std::vector<double> loss;   ///< m, mean height lost over the segment (> 0: material removed)
  std::vector<double> rate;   ///< m/s, loss over the interval's seconds
};

/// `earlier` and `later` are plate profiles of one ring of `plates` (read_profile_csv);
/// `segments` equal segments of the earlier profile; `hours` between them. Throws InputError
/// when a vertex's normal does not meet the later profile.
MILLSIM_API RealWear real_wear(const ProfileCurve& earlier, const ProfileCurve& later, int plates, int segments,
                               double hours);

}  // namespace millsim
