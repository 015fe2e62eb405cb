// Statistics of a run's time series: batch means with their standard error, and the
// pseudo-steady state of the centre of gravity (docs/report.md).
#include <millsim/app/report/statistics.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace millsim {

MeanError batch_mean(const std::vector<double>& values, int batches) {
  const std::size_t size = values.size() / static_cast<std::size_t>(batches);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (size == 0) return {nan, nan};
  std::vector<double> means(static_cast<std::size_t>(batches), 0.0);
  for (std::size_t b = 0; b < means.size(); ++b) {
    for (std::size_t i = b * size; i < (b + 1) * size; ++i) means[b] += values[i];
    means[b] /= static_cast<double>(size);
  }
  double mean = 0.0, spread = 0.0;
  for (double m : means) mean += m;
  mean /= batches;
  for (double m : means) spread += (m - mean) * (m - mean);
  return {mean, std::sqrt(spread / (batches - 1)) / std::sqrt(static_cast<double>(batches))};
}

namespace {

struct Blocks {
  std::vector<double> start, x, z;
};

Blocks block_means(const std::vector<double>& time, const std::vector<double>& x, const std::vector<double>& z,
                   double length) {
  Blocks blocks;
  std::vector<int> counts;
  for (std::size_t i = 0; i < time.size(); ++i) {
    const double start = std::floor(time[i] / length + 1e-9) * length;
    if (blocks.start.empty() || start > blocks.start.back() + 0.5 * length) {
      blocks.start.push_back(start);
      blocks.x.push_back(0.0);
      blocks.z.push_back(0.0);
      counts.push_back(0);
    }
    blocks.x.back() += x[i];
    blocks.z.back() += z[i];
    ++counts.back();
  }
  for (std::size_t b = 0; b < counts.size(); ++b) {
    blocks.x[b] /= counts[b];
    blocks.z[b] /= counts[b];
  }
  return blocks;
}

/// Mean of v[from..] and the scatter of its values estimated from successive differences
/// (sqrt(mean (v[i+1] - v[i])^2 / 2)), which a slow drift does not inflate.
std::pair<double, double> mean_and_scatter(const std::vector<double>& v, std::size_t from) {
  double mean = 0.0, squares = 0.0;
  for (std::size_t i = from; i < v.size(); ++i) mean += v[i];
  mean /= static_cast<double>(v.size() - from);
  for (std::size_t i = from + 1; i < v.size(); ++i) squares += (v[i] - v[i - 1]) * (v[i] - v[i - 1]);
  const std::size_t differences = v.size() - from - 1;
  return {mean, differences > 0 ? std::sqrt(squares / differences / 2.0) : 0.0};
}

}  // namespace

SteadyState detect_steady_state(const std::vector<double>& time, const std::vector<double>& x,
                                const std::vector<double>& z, const SteadyCriterion& criterion) {
  SteadyState result;
  if (time.size() < 2) {
    result.reason = "fewer than two samples";
    return result;
  }
  const Blocks blocks = block_means(time, x, z, criterion.block);
  const double reference_start = time.back() - criterion.reference_fraction * (time.back() - time.front());
  std::size_t first_reference = 0;
  while (first_reference < blocks.start.size() && blocks.start[first_reference] < reference_start - 1e-9) ++first_reference;
  if (blocks.start.size() - first_reference < static_cast<std::size_t>(criterion.min_reference_blocks)) {
    std::ostringstream why;
    why << "the run is too short: its last " << criterion.reference_fraction * 100 << " % holds fewer than "
        << criterion.min_reference_blocks << " blocks of " << criterion.block << " s";
    result.reason = why.str();
    return result;
  }
  const auto [mx, sx] = mean_and_scatter(blocks.x, first_reference);
  const auto [mz, sz] = mean_and_scatter(blocks.z, first_reference);
  result.reference_x = mx;
  result.reference_z = mz;
  const double relative = criterion.relative * std::hypot(mx - criterion.x_axis, mz - criterion.z_axis);
  result.tolerance_x = std::max({criterion.sigmas * sx, relative, criterion.floor});
  result.tolerance_z = std::max({criterion.sigmas * sz, relative, criterion.floor});
  std::size_t first = blocks.start.size();
  while (first > 0 && std::abs(blocks.x[first - 1] - mx) <= result.tolerance_x &&
         std::abs(blocks.z[first - 1] - mz) <= result.tolerance_z)
    --first;
  if (first > first_reference) {
    result.reason = "the centre of gravity still drifts in the run's last part";
    return result;
  }
  result.found = true;
  result.start = std::max(blocks.start[first], time.front());
  return result;
}

}  // namespace millsim
