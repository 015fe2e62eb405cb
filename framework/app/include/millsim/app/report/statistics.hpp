#pragma once
/// Statistics of a run's time series (docs/report.md): batch means with their standard error and
/// the pseudo-steady state of the centre of gravity.
#include <millsim/export.hpp>

#include <string>
#include <vector>

namespace millsim {

struct MeanError {
  double mean = 0.0;
  double error = 0.0;  ///< standard error of the mean (NaN when there are too few samples)
};

/// Mean and standard error by batch means: the samples are cut into `batches` consecutive
/// batches; the error is the standard deviation of the batch means over sqrt(batches), which
/// allows for the correlation of neighbouring samples (tools/window_stats.py does the same).
MILLSIM_API MeanError batch_mean(const std::vector<double>& values, int batches = 10);

/// The pseudo-steady-state criterion (docs/report.md): block means of the centre of gravity's
/// x and z over `block` seconds; the reference is the mean of the blocks in the run's last
/// `reference_fraction`; the steady state starts with the first block from which on every
/// block mean lies within the tolerance of the reference, in x and in z. The tolerance is the
/// largest of `relative` times the reference's distance from the axis (the drive power is
/// m g x_cog omega, so 1 % of it is about 1 % of the power), `sigmas` times the scatter of the
/// reference blocks (estimated from successive differences, so that a drift does not widen it)
/// and `floor`. A charge still drifting through the reference part has no steady state.
struct SteadyCriterion {
  double block = 0.1;
  double reference_fraction = 0.5;
  double relative = 0.01;
  double sigmas = 4.0;
  double floor = 1e-4;  ///< m
  int min_reference_blocks = 4;
  double x_axis = 0.0, z_axis = 0.0;  ///< m: the mill axis
};

struct SteadyState {
  bool found = false;
  double start = 0.0;  ///< s: the first steady block's start
  std::string reason;  ///< why none was found
  double reference_x = 0.0, reference_z = 0.0, tolerance_x = 0.0, tolerance_z = 0.0;
};

MILLSIM_API SteadyState detect_steady_state(const std::vector<double>& time, const std::vector<double>& x,
                                            const std::vector<double>& z, const SteadyCriterion& criterion = {});
}  // namespace millsim
