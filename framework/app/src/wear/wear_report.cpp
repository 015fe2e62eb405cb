#include <millsim/io/csv.hpp>
#include <millsim/app/report/text.hpp>
#include <millsim/app/scene/plate.hpp>
#include <millsim/app/wear/wear_report.hpp>
#include <millsim/error.hpp>
#include <millsim/io/hdf5.hpp>
#include <millsim/scene.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <numeric>
#include <sstream>

namespace millsim {

namespace fs = std::filesystem;

namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;

double wrap_angle(double a) {
  a = std::fmod(a, two_pi);
  return a < 0.0 ? a + two_pi : a;
}

/// Master facet of each facet: its segment on a 1D mesh, else its index within its plate.
std::vector<int> master_indices(const std::vector<std::int32_t>& plate, const std::vector<std::int32_t>& segment,
                                int plates, bool one_dimensional) {
  const std::size_t facets = plate.size();
  std::vector<int> master(facets);
  if (one_dimensional) {
    for (std::size_t f = 0; f < facets; ++f) master[f] = segment[f];
    return master;
  }
  if (facets % static_cast<std::size_t>(plates) != 0)
    throw InputError("the liner's " + std::to_string(facets) + " facets do not split into " + std::to_string(plates) +
                     " identical plates: no master plate");
  const std::size_t per_plate = facets / static_cast<std::size_t>(plates);
  for (std::size_t f = 0; f < facets; ++f) {
    if (static_cast<std::size_t>(plate[f]) != f / per_plate)
      throw InputError("facet " + std::to_string(f) + " is not in plate order (plate " + std::to_string(plate[f]) +
                       "): the plates are not copies of one plate mesh, so there is no master plate");
    master[f] = static_cast<int>(f % per_plate);
  }
  return master;
}

}  // namespace

double PlateMap::sector() const { return plates > 0 ? two_pi / plates : 0.0; }

double nominal_plate_x_mm(double angle, double sector) {
  return -0.5 * nominal_plate_width_mm + nominal_plate_width_mm * angle / sector;
}

PlateMap map_master_plate(const std::vector<Vec3>& vertices, const std::vector<std::int32_t>& triangles,
                          const std::vector<std::int32_t>& plate, const std::vector<std::int32_t>& segment) {
  const std::size_t facets = plate.size();
  if (triangles.size() != 3 * facets || segment.size() != facets)
    throw InputError("the liner's facet tables disagree in length");
  PlateMap map;
  for (std::size_t f = 0; f < facets; ++f) {
    if (plate[f] < 0) throw InputError("facet " + std::to_string(f) + " belongs to no plate: the mesh is not a plate liner");
    map.plates = std::max(map.plates, plate[f] + 1);
  }
  if (facets == 0) throw InputError("the mesh has no facets");
  map.one_dimensional = std::all_of(segment.begin(), segment.end(), [](std::int32_t s) { return s >= 0; });
  map.master = master_indices(plate, segment, map.plates, map.one_dimensional);
  const std::size_t masters = static_cast<std::size_t>(*std::max_element(map.master.begin(), map.master.end()) + 1);
  map.angle.assign(masters, 0.0);
  map.radius.assign(masters, 0.0);
  map.y.assign(masters, 0.0);
  map.area.assign(masters, 0.0);
  map.count.assign(masters, 0);
  map.y_low = INFINITY;
  map.y_high = -INFINITY;
  for (const Vec3& v : vertices) {
    map.y_low = std::min(map.y_low, v.y());
    map.y_high = std::max(map.y_high, v.y());
  }
  for (std::size_t f = 0; f < facets; ++f) {
    const Vec3 &a = vertices.at(static_cast<std::size_t>(triangles[3 * f])),
               &b = vertices.at(static_cast<std::size_t>(triangles[3 * f + 1])),
               &c = vertices.at(static_cast<std::size_t>(triangles[3 * f + 2]));
    const Vec3 centroid = (a + b + c) / 3.0;
    const auto m = static_cast<std::size_t>(map.master[f]);
    map.angle[m] += wrap_angle(std::atan2(centroid.z(), centroid.x()) - plate[f] * map.sector());
    map.radius[m] += std::hypot(centroid.x(), centroid.z());
    map.y[m] += centroid.y();
    map.area[m] += 0.5 * (b - a).cross(c - a).norm();
    ++map.count[m];
  }
  for (std::size_t m = 0; m < masters; ++m) {
    if (map.count[m] == 0) throw InputError("master facet " + std::to_string(m) + " has no facet in any plate");
    map.angle[m] /= map.count[m];
    map.radius[m] /= map.count[m];
    map.y[m] /= map.count[m];
    map.area[m] /= map.count[m];
  }
  return map;
}

MasterStats master_stats(const PlateMap& map, const std::vector<double>& per_facet) {
  const std::size_t masters = map.masters();
  MasterStats s{std::vector<double>(masters, 0.0), std::vector<double>(masters, 0.0),
                std::vector<double>(masters, INFINITY), std::vector<double>(masters, -INFINITY)};
  for (std::size_t f = 0; f < per_facet.size(); ++f) {
    const auto m = static_cast<std::size_t>(map.master[f]);
    s.mean[m] += per_facet[f] / map.count[m];
    s.min[m] = std::min(s.min[m], per_facet[f]);
    s.max[m] = std::max(s.max[m], per_facet[f]);
  }
  for (std::size_t f = 0; f < per_facet.size(); ++f) {
    const auto m = static_cast<std::size_t>(map.master[f]);
    s.std[m] += (per_facet[f] - s.mean[m]) * (per_facet[f] - s.mean[m]) / map.count[m];
  }
  for (double& v : s.std) v = std::sqrt(v);
  return s;
}

std::vector<double> rate_convergence(const std::vector<std::vector<double>>& master_rates) {
  std::vector<double> c;
  for (std::size_t k = 1; k < master_rates.size(); ++k) {
    const std::vector<double>&now = master_rates[k], &before = master_rates[k - 1];
    double change = 0.0, total = 0.0;
    for (std::size_t m = 0; m < now.size(); ++m) {
      change += std::abs(now[m] - before[m]);
      total += now[m];
    }
    c.push_back(total > 0.0 ? change / total : 0.0);
  }
  return c;
}

namespace {

/// The axial bin of master facet m among `bins` equal bins over the mesh's length.
std::size_t axial_bin(const PlateMap& map, std::size_t m, int bins) {
  return static_cast<std::size_t>(std::clamp(static_cast<int>((map.y[m] - map.y_low) / (map.y_high - map.y_low) * bins), 0, bins - 1));
}

}  // namespace

AxialSpectrum axial_spectrum(const PlateMap& map, const std::vector<double>& master_field, int bins) {
  AxialSpectrum spectrum;
  spectrum.bin_mean.assign(static_cast<std::size_t>(bins), 0.0);
  std::vector<double> weight(static_cast<std::size_t>(bins), 0.0);
  for (std::size_t m = 0; m < master_field.size(); ++m) {
    const double w = map.area.size() == master_field.size() ? map.area[m] : 1.0;
    spectrum.bin_mean[axial_bin(map, m, bins)] += w * master_field[m];
    weight[axial_bin(map, m, bins)] += w;
  }
  for (int b = 0; b < bins; ++b) {
    if (!(weight[static_cast<std::size_t>(b)] > 0.0))
      throw InputError("axial bin " + std::to_string(b) + " of " + std::to_string(bins) + " holds no facet: use fewer bins");
    spectrum.bin_mean[static_cast<std::size_t>(b)] /= weight[static_cast<std::size_t>(b)];
    spectrum.mean += spectrum.bin_mean[static_cast<std::size_t>(b)] / bins;
  }
  const double width = map.y_high - map.y_low;
  for (int k = 1; k <= bins / 2; ++k) {
    double re = 0.0, im = 0.0;
    for (int b = 0; b < bins; ++b) {
      const double phase = two_pi * k * b / bins, value = spectrum.bin_mean[static_cast<std::size_t>(b)] - spectrum.mean;
      re += value * std::cos(phase);
      im -= value * std::sin(phase);
    }
    spectrum.wavelength.push_back(width / k);
    spectrum.amplitude.push_back(2.0 / bins * std::hypot(re, im));
  }
  return spectrum;
}

MeasuredLoss read_measured_loss(const fs::path& file) {
  if (!std::ifstream(file)) throw InputError(file.string() + ": cannot read the measured profiles");
  const CsvColumns table = read_csv_columns(file);  // file:line for a bad value or a short row
  for (const char* name : {"x_mm", "2383h_avg", "7060h_max", "7060h_min"})
    if (!table.has(name))
      throw InputError(file.string() + ":" + std::to_string(table.header_line) + ": expected a header with the column '" +
                       name + "'");
  const std::vector<double>&x = table["x_mm"], &earlier = table["2383h_avg"];
  const std::vector<double>&later_max = table["7060h_max"], &later_min = table["7060h_min"];
  MeasuredLoss loss;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const std::string at = file.string() + ":" + std::to_string(table.lines[k]) + ": ";
    for (const std::vector<double>* column : {&x, &earlier, &later_max, &later_min})
      if (!std::isfinite((*column)[k])) throw InputError(at + "expected finite numbers");
    if (k > 0 && !(x[k] > x[k - 1]))
      throw InputError(at + "stations must rise: x_mm " + std::to_string(x[k]) + " after " + std::to_string(x[k - 1]));
    loss.x_mm.push_back(x[k]);
    loss.earlier_mm.push_back(earlier[k]);
    loss.loss_mm.push_back(earlier[k] - 0.5 * (later_max[k] + later_min[k]));
  }
  if (loss.x_mm.size() < 2) throw InputError(file.string() + ": expected a header and at least two stations");
  return loss;
}

namespace {

/// Bins of about 12.5 mm for the axial spectrum (a 15 mm mesh's centroids leave finer bins
/// empty), at most one per 20 master facets, and fewer where a bin would hold no facet.
int spectrum_bins(const PlateMap& map) {
  const int by_width = static_cast<int>(std::lround((map.y_high - map.y_low) / 0.0125));
  for (int bins = std::max(2, std::min(by_width, static_cast<int>(map.masters() / 20))); bins > 2; --bins) {
    std::vector<char> filled(static_cast<std::size_t>(bins), 0);
    for (std::size_t m = 0; m < map.masters(); ++m) filled[axial_bin(map, m, bins)] = 1;
    if (std::all_of(filled.begin(), filled.end(), [](char f) { return f != 0; })) return bins;
  }
  return 2;
}

struct MeshTables {
  std::string name;
  PlateMap map;
};

std::vector<std::vector<double>> rows_of(const std::vector<double>& table, std::size_t columns) {
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i + columns <= table.size(); i += columns)
    rows.emplace_back(table.begin() + static_cast<std::ptrdiff_t>(i), table.begin() + static_cast<std::ptrdiff_t>(i + columns));
  return rows;
}

/// The files of the report, opened with their headers.
struct ReportFiles {
  std::ofstream plate, convergence, spectra;
  H5File h5;
  ReportFiles(const fs::path& dir, bool with_spectra)
      : plate(dir / "master_plate.csv"), convergence(dir / "convergence.csv"), h5(H5File::create(dir / "master_plate.h5")) {
    plate << std::setprecision(10)
          << "model,mesh,master_facet,angle_deg,x_nominal_mm,radius_m,y_m,area_m2,facets,rate_mean,rate_std,rate_min,"
             "rate_max,value_per_area_mean,contacts_mean,new_contacts_mean,rate_unit\n";
    convergence << std::setprecision(10) << "model,mesh,rotation,recorded_s,convergence\n";
    if (with_spectra) {
      spectra.open(dir / "axial_spectrum.csv");
      spectra << std::setprecision(10) << "model,mesh,k,wavelength_mm,amplitude,relative_amplitude\n";
    }
  }
  bool good(bool with_spectra) const { return plate && convergence && (!with_spectra || spectra); }
};

void write_measured_loss(const fs::path& file, const fs::path& source, const MeasuredLoss& loss) {
  std::ofstream table(file);
  table << "# from " << source.string() << ": z(2383 h) - z(7060 h), z(7060 h) = (max + min) / 2\n"
        << "x_mm,loss_mm,z_2383h_mm\n";
  for (std::size_t k = 0; k < loss.x_mm.size(); ++k)
    table << loss.x_mm[k] << ',' << loss.loss_mm[k] << ',' << loss.earlier_mm[k] << '\n';
}

/// Each mesh of wear.h5 mapped onto its master plate; meshes without one get a note.
std::vector<MeshTables> read_plate_maps(const H5File& in, WearReport& report) {
  std::vector<MeshTables> meshes;
  for (const std::string& mesh : in.members("/meshes")) {
    const std::string at = "/meshes/" + mesh + "/";
    try {
      meshes.push_back({mesh, map_master_plate(in.read_vec3(at + "vertices"), in.read_ints(at + "triangles", 3),
                                               in.read_ints(at + "plate"), in.read_ints(at + "segment"))});
    } catch (const InputError& e) {
      report.lines.push_back("mesh " + mesh + " skipped: " + e.what());
    }
  }
  return meshes;
}

void write_master_geometry(H5File& out, const std::string& mesh, const PlateMap& map, const std::vector<double>& angle_deg,
                           const std::vector<double>& x_mm) {
  out.write("/" + mesh + "/angle_deg", angle_deg);
  out.write("/" + mesh + "/x_nominal_mm", x_mm);
  out.write("/" + mesh + "/radius_m", map.radius);
  out.write("/" + mesh + "/y_m", map.y);
  out.write("/" + mesh + "/facets", std::vector<std::int32_t>(map.count.begin(), map.count.end()));
  out.set_attribute("/" + mesh, "plates", static_cast<std::int64_t>(map.plates));
  out.set_attribute("/" + mesh, "one_dimensional", static_cast<std::int64_t>(map.one_dimensional));
}

/// The master rates after each recorded rotation and their convergence; returns c_k of the last
/// rotation k (or NaN without two rotations) and sets `last_rotation`.
double report_rotations(const H5File& in, ReportFiles& files, const std::string& model, const std::string& mesh,
                        const PlateMap& map, int& last_rotation) {
  const std::string at = "/models/" + model + "/" + mesh + "/rotations/";
  if (!in.has(at + "rate")) return NAN;
  const std::vector<double> recorded = in.read_doubles(at + "recorded_s");
  std::vector<std::vector<double>> master_rates;
  for (const auto& rates : rows_of(in.read_doubles(at + "rate", map.master.size()), map.master.size()))
    master_rates.push_back(master_stats(map, rates).mean);
  std::vector<std::int32_t> index(master_rates.size());
  std::iota(index.begin(), index.end(), 1);  // files of millsim before 0.1's rotation index: 1..K
  if (in.has(at + "index")) index = in.read_ints(at + "index");
  const std::vector<double> c = rate_convergence(master_rates);
  std::vector<double> flat;
  for (const auto& r : master_rates) flat.insert(flat.end(), r.begin(), r.end());
  const std::string group = "/" + mesh + "/" + model + "/rotations/";
  files.h5.write(group + "rate_mean", flat, map.masters());
  files.h5.write(group + "convergence", c);
  for (std::size_t k = 0; k < c.size(); ++k)
    files.convergence << model << ',' << mesh << ',' << index[k + 1] << ',' << recorded[k + 1] << ',' << c[k] << '\n';
  if (!index.empty()) last_rotation = index.back();
  return c.empty() ? NAN : c.back();
}

void report_spectrum(ReportFiles& files, const std::string& model, const std::string& mesh, const PlateMap& map,
                     const std::vector<double>& master_rate) {
  const AxialSpectrum spectrum = axial_spectrum(map, master_rate, spectrum_bins(map));
  for (std::size_t k = 0; k < spectrum.amplitude.size(); ++k)
    files.spectra << model << ',' << mesh << ',' << k + 1 << ',' << 1e3 * spectrum.wavelength[k] << ','
                  << spectrum.amplitude[k] << ',' << spectrum.amplitude[k] / spectrum.mean << '\n';
  const std::string group = "/" + mesh + "/" + model + "/axial/";
  files.h5.write(group + "bin_mean", spectrum.bin_mean);
  files.h5.write(group + "wavelength_m", spectrum.wavelength);
  files.h5.write(group + "amplitude", spectrum.amplitude);
}

/// The two highest local maxima of a field along the plate (values in plate order), as
/// "x = X mm (V)" for the summary lines; the highest value alone when the field has no interior maximum.
std::string peaks_text(const std::vector<double>& x_mm, const std::vector<double>& value, int digits) {
  std::vector<std::size_t> maxima;
  for (std::size_t k = 1; k + 1 < value.size(); ++k)
    if (value[k] > value[k - 1] && value[k] >= value[k + 1]) maxima.push_back(k);
  if (maxima.empty()) maxima.push_back(static_cast<std::size_t>(std::max_element(value.begin(), value.end()) - value.begin()));
  std::sort(maxima.begin(), maxima.end(), [&](std::size_t a, std::size_t b) { return value[a] > value[b]; });
  std::ostringstream text;
  for (std::size_t i = 0; i < std::min<std::size_t>(2, maxima.size()); ++i)
    text << (i ? ", then " : "") << "x = " << std::setprecision(3) << x_mm[maxima[i]] << " mm (" << std::setprecision(digits)
         << value[maxima[i]] << ")";
  return text.str();
}

/// Why a model has no convergence c_k: it compares the rates after two recorded rotations.
std::string short_recording_note(const H5File& in, const std::string& model, const std::string& mesh, int rotations) {
  const double recorded = in.double_attribute("/models/" + model, "recorded_s");
  const double period = in.double_attribute("/", "rotation_period_s");  // 0: no turning mesh
  std::ostringstream note;
  note << std::setprecision(4) << model << " on " << mesh << ": no convergence c_k: it recorded " << recorded << " s, "
       << (std::isfinite(period) && period > 0.0 ? std::to_string(rotations) + " full rotation(s) of the mill (" +
                                                       short_number(period, 4) + " s each)"
                                                 : std::string("and the scene has no turning mesh"))
       << ", and c_k compares the rates after two; run longer (or record from earlier) for it";
  return note.str();
}

/// Models that recorded nothing (the run ended before their record_from), with why.
std::vector<std::string> silent_models(const H5File& in, const std::vector<std::string>& models) {
  std::vector<std::string> out;
  for (const std::string& model : models)
    if (!(in.double_attribute("/models/" + model, "recorded_s") > 0.0))
      out.push_back(model + " (it records from " + short_number(in.double_attribute("/models/" + model, "record_from_s"), 4) +
                    " s; the run ended at " + short_number(in.double_attribute("/", "time_s"), 4) + " s)");
  return out;
}

/// One model on one mesh: the master plate's table rows and datasets, rotations, spectrum, and
/// the terminal's summary line.
void report_model(const H5File& in, ReportFiles& files, const std::string& model, const MeshTables& mesh,
                  const std::vector<double>& angle_deg, const std::vector<double>& x_mm, WearReport& report) {
  const PlateMap& map = mesh.map;
  const std::string at = "/models/" + model + "/" + mesh.name + "/";
  const MasterStats rate = master_stats(map, in.read_doubles(at + "rate"));
  const std::vector<double> per_area = master_stats(map, in.read_doubles(at + "value_per_area")).mean;
  auto optional_mean = [&](const std::string& name) {
    return in.has(at + name) ? master_stats(map, in.read_doubles(at + name)).mean : std::vector<double>(map.masters(), NAN);
  };
  const std::vector<double> contacts = optional_mean("contacts"), new_contacts = optional_mean("new_contacts");
  const std::string rate_unit = in.string_attribute("/models/" + model, "rate_unit");
  for (std::size_t m = 0; m < map.masters(); ++m)
    files.plate << model << ',' << mesh.name << ',' << m << ',' << angle_deg[m] << ',' << x_mm[m] << ',' << map.radius[m]
                << ',' << map.y[m] << ',' << map.area[m] << ',' << map.count[m] << ',' << rate.mean[m] << ','
                << rate.std[m] << ',' << rate.min[m] << ',' << rate.max[m] << ',' << per_area[m] << ',' << contacts[m]
                << ',' << new_contacts[m] << ',' << rate_unit << '\n';
  const std::string group = "/" + mesh.name + "/" + model;
  files.h5.write(group + "/rate_mean", rate.mean);
  files.h5.write(group + "/rate_std", rate.std);
  files.h5.write(group + "/rate_min", rate.min);
  files.h5.write(group + "/rate_max", rate.max);
  files.h5.write(group + "/value_per_area_mean", per_area);
  files.h5.set_attribute(group, "rate_unit", rate_unit);
  files.h5.set_attribute(group, "recorded_s", in.double_attribute("/models/" + model, "recorded_s"));

  int last_rotation = 0;
  const double last_c = report_rotations(in, files, model, mesh.name, map, last_rotation);
  if (!map.one_dimensional) try {
      report_spectrum(files, model, mesh.name, map, rate.mean);
    } catch (const InputError& e) {
      report.lines.push_back(model + " on " + mesh.name + ": no axial spectrum (" + e.what() + ")");
    }
  const double mean = std::accumulate(rate.mean.begin(), rate.mean.end(), 0.0) / static_cast<double>(map.masters());
  std::ostringstream line;
  line << std::setprecision(4) << model << " on " << mesh.name << ": mean " << mean << " " << rate_unit << ", peaks (" << rate_unit << ") ";
  if (map.one_dimensional) {
    line << peaks_text(x_mm, rate.mean, 4);  // master facets in plate order
  } else {
    const auto peak = static_cast<std::size_t>(std::max_element(rate.mean.begin(), rate.mean.end()) - rate.mean.begin());
    line << "highest at x = " << std::setprecision(3) << x_mm[peak] << " mm (" << std::setprecision(4) << rate.mean[peak] << ")";
  }
  if (std::isfinite(last_c)) line << std::setprecision(3) << ", convergence c_" << last_rotation << " = " << last_c;
  report.lines.push_back(line.str());
  if (!std::isfinite(last_c)) report.lines.push_back(short_recording_note(in, model, mesh.name, last_rotation));
}

}  // namespace

WearReport make_wear_report(const fs::path& run_dir, fs::path output, const fs::path& measured) {
  const fs::path file = run_dir / "wear.h5";
  if (!fs::exists(file))
    throw InputError(file.string() + ": no such file (a run writes it when its scenario has wear models)");
  const H5File in = H5File::open(file);
  WearReport report;
  report.output = output.empty() ? run_dir / "wear" : output;
  const MeasuredLoss loss = measured.empty() ? MeasuredLoss{} : read_measured_loss(measured);  // bad input first
  const std::vector<MeshTables> meshes = read_plate_maps(in, report);
  if (meshes.empty())
    throw InputError(file.string() + ": nothing to map: no mesh of the run is a mill liner with plates (" + joined(report.lines) +
                     "); `millsim wear` maps a `mill` body's liner onto its master plate (docs/wear.md#master-plate-and-convergence)");
  const std::vector<std::string> all_models = in.members("/models"), silent = silent_models(in, all_models);
  if (silent.size() == all_models.size())
    throw InputError(file.string() + ": nothing to map: no wear model recorded anything: " + joined(silent) +
                     "; run longer, or give an earlier record_from (every model's: --set 'wear.*.record_from=SECONDS')");
  for (const std::string& model : all_models)
    if (std::none_of(silent.begin(), silent.end(), [&](const std::string& s) { return s.rfind(model + " (", 0) == 0; }))
      report.models.push_back(model);
  for (const std::string& note : silent) report.lines.push_back("skipped, recorded nothing: " + note);
  fs::create_directories(report.output);
  if (!measured.empty()) {
    write_measured_loss(report.output / "measured_loss.csv", measured, loss);
    report.lines.push_back("measured loss 2383-7060 h, peaks (mm) " + peaks_text(loss.x_mm, loss.loss_mm, 3));
  }
  for (const MeshTables& m : meshes) report.meshes.push_back(m.name);
  const bool any_2d = std::any_of(meshes.begin(), meshes.end(), [](const MeshTables& m) { return !m.map.one_dimensional; });
  ReportFiles files(report.output, any_2d);
  for (const MeshTables& mesh : meshes) {
    std::vector<double> angle_deg, x_mm;
    for (std::size_t m = 0; m < mesh.map.masters(); ++m) {
      angle_deg.push_back(mesh.map.angle[m] * 180.0 / std::numbers::pi);
      x_mm.push_back(nominal_plate_x_mm(mesh.map.angle[m], mesh.map.sector()));
    }
    write_master_geometry(files.h5, mesh.name, mesh.map, angle_deg, x_mm);
    for (const std::string& model : report.models) report_model(in, files, model, mesh, angle_deg, x_mm, report);
  }
  if (!files.good(any_2d)) throw std::runtime_error("cannot write the wear report in " + report.output.string());
  return report;
}

}  // namespace millsim
