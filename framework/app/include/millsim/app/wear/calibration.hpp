#pragma once
/// The fit of the wear constant K (docs/wear-study.md#calibration-wear_constant-calibrate): per
/// wear model and interval between measured profiles, the least-squares K of the real
/// height-loss rate b against the DEM rate a over the master facets, K = sum(a b) / sum(a^2); the
/// model's K weighted by the intervals' hours; each interval's mean squared error with that K,
/// relative to the interval's worst model; the best model by the smallest sum of those.
#include <millsim/export.hpp>

#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace millsim {

/// One interval's data on the master plate.
struct MILLSIM_API CalibrationInterval {
  double from_h = 0.0, to_h = 0.0;
  std::map<std::string, std::vector<double>> dem_rate;  ///< per model: a per master facet (the model's unit per m^2 and s)
  std::vector<double> real_rate;                         ///< b per master facet, m/s
  /// The independent data of the interval: the measured profiles' points per plate, when fewer
  /// than the facets the real rate is interpolated to (0: the facets)
  std::size_t stations = 0;
};

struct MILLSIM_API CalibrationFit {
  std::vector<std::string> models;                   ///< in the order of the first interval's map
  std::map<std::string, std::vector<double>> k;      ///< per interval; NaN where the DEM rates are zero or oppose the real
  std::map<std::string, double> k_weighted;          ///< the intervals' K weighted by their hours
  std::map<std::string, std::vector<double>> mse;    ///< per interval, with k_weighted
  std::map<std::string, std::vector<double>> relative;  ///< per interval: mse over the interval's worst model's
  std::map<std::string, double> score;               ///< the sum of `relative`
  std::string best = "none";                         ///< the smallest finite score's model
  /// K's standard error: a least-squares K through the origin over every interval, from the
  /// facets' residuals about k_weighted with the measured stations as the independent data,
  /// sqrt(mean(e^2) / mean(a^2) / (N - 1)), means over the facets, N the stations of every
  /// interval (CalibrationInterval::stations, or the facets); NaN without a K.
  std::map<std::string, double> k_standard_error;
  /// How far the intervals' own K lie from k_weighted: the largest |K_i - k_weighted|.
  std::map<std::string, double> k_spread;
};

/// The half-width of K's band (docs/wear-study.md#bands): the larger of the standard error and the
/// spread between intervals, and which it is ("standard_error" or "interval_spread").
struct MILLSIM_API WearConstantBand {
  double k = NAN, standard_error = NAN, spread = NAN, half_width = NAN;
  std::string basis;
};
MILLSIM_API WearConstantBand wear_constant_band(const CalibrationFit& fit, const std::string& model);

/// Fits every model of `intervals` (all hold the same models). Throws InputError for no interval.
MILLSIM_API CalibrationFit fit_wear_constants(const std::vector<CalibrationInterval>& intervals);

}  // namespace millsim
