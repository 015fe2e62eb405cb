#pragma once
/// The master plate of a run's wear outputs (docs/wear.md#master-plate-and-convergence): every
/// facet averaged with the same facet of every plate (and, on a 1D mesh, with the facets of its
/// axial stripe), with its spread; the convergence of the rates over the recorded rotations;
/// CSV and HDF5 for `millsim wear RUN`.
#include <millsim/export.hpp>
#include <millsim/scene.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace millsim {

/// Which master facet each facet of a liner mesh is.
struct MILLSIM_API PlateMap {
  int plates = 0;
  bool one_dimensional = false;  ///< master facets are the profile's segments (stripes over rows)
  std::vector<int> master;       ///< per facet
  // per master facet, from the mesh (mean over its facets)
  std::vector<double> angle;     ///< rad, of the facets' centroids from the plate's start
  std::vector<double> radius;    ///< m, centroids' distance from the axis
  std::vector<double> y;         ///< m, centroids' axial position
  std::vector<double> area;      ///< m^2, of one of its facets (their mean)
  double y_low = 0.0, y_high = 0.0;  ///< the mesh's axial extent
  std::vector<int> count;        ///< facets mapped onto it
  std::size_t masters() const { return angle.size(); }
  double sector() const;         ///< rad per plate
};

/// From the mesh as wear.h5 stores it: vertices (x, y, z), triangles, and per facet its plate and
/// segment (-1 where unknown). The mill axis is y; plate p starts at angle p * 360 / plates.
/// A mesh with segments is mapped by segment; otherwise each plate must hold the same number of
/// facets in the same order (the 2D mesh copied to every plate). Throws InputError otherwise.
MILLSIM_API PlateMap map_master_plate(const std::vector<Vec3>& vertices, const std::vector<std::int32_t>& triangles,
                                      const std::vector<std::int32_t>& plate, const std::vector<std::int32_t>& segment);

/// Position along a plate as the measured profiles give it (docs/decisions.md D49): x from -250 to
/// +250 mm over the plate's sector, for `angle` from the plate's start.
MILLSIM_API double nominal_plate_x_mm(double angle, double sector);

struct MILLSIM_API MasterStats {
  std::vector<double> mean, std, min, max;  ///< per master facet (std: population, over its facets)
};
MILLSIM_API MasterStats master_stats(const PlateMap& map, const std::vector<double>& per_facet);

/// c_k = sum |R_k - R_(k-1)| / sum R_k over the master facets, for k = 2..K (R_k: the master
/// rates after k rotations, `master_rates` row k-1, master_stats' means); entry k-2 holds c_k.
MILLSIM_API std::vector<double> rate_convergence(const std::vector<std::vector<double>>& master_rates);

/// The axial spectrum of a master-plate field on a 2D mesh: the field averaged over the plate in
/// `bins` equal axial bins (weighted by the master facets' areas where the map has them), and the amplitude of its Fourier components k = 1..bins/2 (wavelength
/// (y_high - y_low) / k): 2/bins |sum_b (F_b - mean) exp(-2 pi i k b / bins)|.
struct MILLSIM_API AxialSpectrum {
  std::vector<double> bin_mean;   ///< per axial bin
  std::vector<double> wavelength; ///< m, per k = 1..bins/2
  std::vector<double> amplitude;  ///< per k, in the field's unit
  double mean = 0.0;
};
MILLSIM_API AxialSpectrum axial_spectrum(const PlateMap& map, const std::vector<double>& master_field, int bins);

struct MILLSIM_API WearReport {
  std::filesystem::path output;
  std::vector<std::string> models, meshes;
  std::vector<std::string> lines;  ///< a summary per model and mesh, for the terminal
};

/// The measured height loss between two profiles of a measured-profiles CSV ('#' comments, a
/// header naming its columns, a row per station x_mm rising): z(2383 h) - z(7060 h), z(7060 h)
/// the mean of its max and min columns. Throws InputError with file:line on a bad file.
struct MILLSIM_API MeasuredLoss {
  std::vector<double> x_mm, loss_mm, earlier_mm;
};
MILLSIM_API MeasuredLoss read_measured_loss(const std::filesystem::path& file);

/// Reads RUN/wear.h5 and writes master_plate.csv, master_plate.h5, convergence.csv and, for a 2D
/// mesh, axial_spectrum.csv to `output` (default RUN/wear); with `measured`, also measured_loss.csv
/// (read_measured_loss) for the plots.
MILLSIM_API WearReport make_wear_report(const std::filesystem::path& run_dir, std::filesystem::path output = {},
                                        const std::filesystem::path& measured = {});

}  // namespace millsim
