#include <millsim/app/wear/calibration.hpp>

#include <millsim/error.hpp>

#include <algorithm>
#include <cmath>

namespace millsim {

namespace {

/// K = sum(a b) / sum(a^2), NaN when no rate or rates opposite to the real: no K.
double least_squares_constant(const std::vector<double>& a, const std::vector<double>& b) {
  double ab = 0.0, aa = 0.0;
  for (std::size_t m = 0; m < a.size(); ++m) ab += a[m] * b[m], aa += a[m] * a[m];
  return aa > 0.0 && ab > 0.0 ? ab / aa : NAN;
}

double mean_squared_error(double k, const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0.0;
  for (std::size_t m = 0; m < a.size(); ++m) sum += std::pow(k * a[m] - b[m], 2);
  return sum / static_cast<double>(a.size());
}

/// sqrt(mean(e^2) / mean(a^2) / (N - 1)), e = b - k a, means over every facet of every interval, N
/// their stations: the measured points are the independent data, the facets' rates interpolate them.
double standard_error(double k, const std::vector<CalibrationInterval>& intervals, const std::string& model) {
  double residual2 = 0.0, aa = 0.0;
  std::size_t facets = 0, stations = 0;
  for (const CalibrationInterval& in : intervals) {
    const std::vector<double>& a = in.dem_rate.at(model);
    for (std::size_t m = 0; m < a.size(); ++m) residual2 += std::pow(in.real_rate[m] - k * a[m], 2), aa += a[m] * a[m];
    facets += a.size();
    stations += in.stations > 0 ? std::min(in.stations, a.size()) : a.size();
  }
  return stations > 1 && aa > 0.0 && std::isfinite(k) ? std::sqrt(residual2 / aa / static_cast<double>(stations - 1)) : NAN;
}

}  // namespace

CalibrationFit fit_wear_constants(const std::vector<CalibrationInterval>& intervals) {
  if (intervals.empty()) throw InputError("the calibration needs at least one interval (two measured profiles)");
  CalibrationFit fit;
  for (const auto& [model, rate] : intervals.front().dem_rate) fit.models.push_back(model);
  double total_hours = 0.0;
  for (const CalibrationInterval& in : intervals) total_hours += in.to_h - in.from_h;
  for (const std::string& model : fit.models) {
    double weighted = 0.0;
    for (const CalibrationInterval& in : intervals) {
      fit.k[model].push_back(least_squares_constant(in.dem_rate.at(model), in.real_rate));
      weighted += fit.k[model].back() * (in.to_h - in.from_h);
    }
    fit.k_weighted[model] = weighted / total_hours;
    for (const CalibrationInterval& in : intervals)
      fit.mse[model].push_back(mean_squared_error(fit.k_weighted[model], in.dem_rate.at(model), in.real_rate));
    fit.k_standard_error[model] = standard_error(fit.k_weighted[model], intervals, model);
    double spread = 0.0;
    for (double k : fit.k[model]) spread = std::max(spread, std::abs(k - fit.k_weighted[model]));
    fit.k_spread[model] = std::isfinite(fit.k_weighted[model]) ? spread : NAN;
  }
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    double worst = 0.0;
    for (const std::string& model : fit.models) worst = std::max(worst, fit.mse[model][i]);
    for (const std::string& model : fit.models) {
      const double relative = worst > 0.0 ? fit.mse[model][i] / worst : NAN;
      fit.relative[model].push_back(relative);
      fit.score[model] += relative;
    }
  }
  std::string best;
  for (const std::string& model : fit.models)  // a model without a finite score cannot be best
    if (std::isfinite(fit.score[model]) && (best.empty() || fit.score[model] < fit.score[best])) best = model;
  if (!best.empty()) fit.best = best;
  return fit;
}

WearConstantBand wear_constant_band(const CalibrationFit& fit, const std::string& model) {
  WearConstantBand band;
  if (!fit.k_weighted.count(model)) return band;
  band.k = fit.k_weighted.at(model);
  band.standard_error = fit.k_standard_error.at(model);
  band.spread = fit.k_spread.at(model);
  // the larger: the standard error takes the facets' residuals as independent, which neighbouring
  // facets of a smooth profile are not, and the spread is how K moves as the liner wears, which
  // the residuals of one fit do not see
  const bool spread_larger = band.spread > band.standard_error;
  band.half_width = spread_larger ? band.spread : band.standard_error;
  band.basis = spread_larger ? "interval_spread" : "standard_error";
  return band;
}

}  // namespace millsim
