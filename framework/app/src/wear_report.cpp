#include <millsim/app/wear_report.hpp>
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

PlateMap map_master_plate(const std::vector<double>& vertices, const std::vector<std::int32_t>& triangles,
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
  for (std::size_t v = 0; 3 * v + 1 < vertices.size(); ++v) {
    map.y_low = std::min(map.y_low, vertices[3 * v + 1]);
    map.y_high = std::max(map.y_high, vertices[3 * v + 1]);
  }
  for (std::size_t f = 0; f < facets; ++f) {
    double x = 0.0, y = 0.0, z = 0.0;
    Vec3 corners[3];
    for (int corner = 0; corner < 3; ++corner) {
      const auto v = static_cast<std::size_t>(triangles[3 * f + corner]);
      corners[corner] = Vec3(vertices[3 * v], vertices[3 * v + 1], vertices[3 * v + 2]);
      x += vertices[3 * v] / 3.0;
      y += vertices[3 * v + 1] / 3.0;
      z += vertices[3 * v + 2] / 3.0;
    }
    const auto m = static_cast<std::size_t>(map.master[f]);
    map.angle[m] += wrap_angle(std::atan2(z, x) - plate[f] * map.sector());
    map.radius[m] += std::hypot(x, z);
    map.y[m] += y;
    map.area[m] += 0.5 * (corners[1] - corners[0]).cross(corners[2] - corners[0]).norm();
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

std::vector<double> rate_convergence(const PlateMap& map, const std::vector<std::vector<double>>& rotation_rates) {
  std::vector<double> c;
  for (std::size_t k = 1; k < rotation_rates.size(); ++k) {
    const std::vector<double> now = master_stats(map, rotation_rates[k]).mean;
    const std::vector<double> before = master_stats(map, rotation_rates[k - 1]).mean;
    double change = 0.0, total = 0.0;
    for (std::size_t m = 0; m < now.size(); ++m) {
      change += std::abs(now[m] - before[m]);
      total += now[m];
    }
    c.push_back(total > 0.0 ? change / total : 0.0);
  }
  return c;
}

AxialSpectrum axial_spectrum(const PlateMap& map, const std::vector<double>& master_field, int bins) {
  AxialSpectrum spectrum;
  spectrum.bin_mean.assign(static_cast<std::size_t>(bins), 0.0);
  std::vector<double> weight(static_cast<std::size_t>(bins), 0.0);
  const double width = map.y_high - map.y_low;
  for (std::size_t m = 0; m < master_field.size(); ++m) {
    const int b = std::clamp(static_cast<int>((map.y[m] - map.y_low) / width * bins), 0, bins - 1);
    const double w = map.area.size() == master_field.size() ? map.area[m] : 1.0;
    spectrum.bin_mean[static_cast<std::size_t>(b)] += w * master_field[m];
    weight[static_cast<std::size_t>(b)] += w;
  }
  for (int b = 0; b < bins; ++b) {
    if (!(weight[static_cast<std::size_t>(b)] > 0.0))
      throw InputError("axial bin " + std::to_string(b) + " of " + std::to_string(bins) + " holds no facet: use fewer bins");
    spectrum.bin_mean[static_cast<std::size_t>(b)] /= weight[static_cast<std::size_t>(b)];
    spectrum.mean += spectrum.bin_mean[static_cast<std::size_t>(b)] / bins;
  }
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

namespace {

/// The axial spectrum with bins of about 12.5 mm (a 15 mm mesh's centroids leave finer bins
/// empty), at most one per 20 master facets, and fewer where a bin would hold no facet.
AxialSpectrum master_axial_spectrum(const PlateMap& map, const std::vector<double>& field) {
  const int by_width = static_cast<int>(std::lround((map.y_high - map.y_low) / 0.0125));
  for (int bins = std::max(2, std::min(by_width, static_cast<int>(map.masters() / 20))); bins > 2; --bins) {
    try {
      return axial_spectrum(map, field, bins);
    } catch (const InputError&) {  // an empty bin: try wider ones
    }
  }
  return axial_spectrum(map, field, 2);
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

/// Position along the plate as the measured profiles give it: x from -250 to +250 mm over the
/// sector (nominal: the plate's 500 mm arc, docs/wear.md#master-plate-and-convergence).
double nominal_x_mm(const PlateMap& map, std::size_t m) { return -250.0 + 500.0 * map.angle[m] / map.sector(); }

}  // namespace

MeasuredLoss read_measured_loss(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot read the measured profiles");
  auto fail = [&](int line, const std::string& what) {
    throw InputError(file.string() + ":" + std::to_string(line) + ": " + what);
  };
  std::string text;
  std::vector<std::string> header;
  MeasuredLoss loss;
  int line = 0;
  std::size_t x = 0, earlier = 0, later_max = 0, later_min = 0;
  while (std::getline(in, text)) {
    ++line;
    if (text.empty() || text[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream row(text);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (header.empty()) {
      header = cells;
      auto column = [&](const std::string& name) {
        const auto it = std::find(header.begin(), header.end(), name);
        if (it == header.end()) fail(line, "expected a header with the column '" + name + "'");
        return static_cast<std::size_t>(it - header.begin());
      };
      x = column("x_mm");
      earlier = column("2383h_avg");
      later_max = column("7060h_max");
      later_min = column("7060h_min");
      continue;
    }
    if (cells.size() != header.size())
      fail(line, "expected " + std::to_string(header.size()) + " values, got " + std::to_string(cells.size()));
    auto number = [&](std::size_t k) {
      try {
        std::size_t used = 0;
        const double value = std::stod(cells[k], &used);
        if (used == cells[k].size() && std::isfinite(value)) return value;
      } catch (const std::exception&) {
      }
      fail(line, "column '" + header[k] + "': expected a number, got '" + cells[k] + "'");
      return 0.0;
    };
    const double at = number(x);
    if (!loss.x_mm.empty() && !(at > loss.x_mm.back()))
      fail(line, "stations must rise: x_mm " + cells[x] + " after " + std::to_string(loss.x_mm.back()));
    loss.x_mm.push_back(at);
    loss.earlier_mm.push_back(number(earlier));
    loss.loss_mm.push_back(loss.earlier_mm.back() - 0.5 * (number(later_max) + number(later_min)));
  }
  if (loss.x_mm.size() < 2) throw InputError(file.string() + ": expected a header and at least two stations");
  return loss;
}

WearReport make_wear_report(const fs::path& run_dir, fs::path output, const fs::path& measured) {
  const fs::path file = run_dir / "wear.h5";
  if (!fs::exists(file))
    throw InputError(file.string() + ": no such file (a run writes it when its scenario has wear models)");
  const H5File in = H5File::open(file);
  WearReport report;
  report.output = output.empty() ? run_dir / "wear" : output;
  const MeasuredLoss loss = measured.empty() ? MeasuredLoss{} : read_measured_loss(measured);  // bad input first
  fs::create_directories(report.output);
  if (!measured.empty()) {
    std::ofstream table(report.output / "measured_loss.csv");
    table << "# from " << measured.string() << ": z(2383 h) - z(7060 h), z(7060 h) = (max + min) / 2\n"
          << "x_mm,loss_mm,z_2383h_mm\n";
    for (std::size_t k = 0; k < loss.x_mm.size(); ++k)
      table << loss.x_mm[k] << ',' << loss.loss_mm[k] << ',' << loss.earlier_mm[k] << '\n';
  }
  std::vector<MeshTables> meshes;
  for (const std::string& mesh : in.members("/meshes")) {
    const std::string at = "/meshes/" + mesh + "/";
    std::vector<double> vertices;
    for (const Vec3& v : in.read_vec3(at + "vertices")) vertices.insert(vertices.end(), {v.x(), v.y(), v.z()});
    try {
      meshes.push_back({mesh, map_master_plate(vertices, in.read_ints(at + "triangles", 3), in.read_ints(at + "plate"),
                                               in.read_ints(at + "segment"))});
    } catch (const InputError& e) {
      report.lines.push_back("mesh " + mesh + " skipped: " + e.what());
    }
  }
  report.models = in.members("/models");
  for (const MeshTables& m : meshes) report.meshes.push_back(m.name);

  std::ofstream csv(report.output / "master_plate.csv"), convergence(report.output / "convergence.csv");
  csv << std::setprecision(10);
  convergence << std::setprecision(10);
  csv << "model,mesh,master_facet,angle_deg,x_nominal_mm,radius_m,y_m,area_m2,facets,rate_mean,rate_std,rate_min,rate_max,"
         "value_per_area_mean,contacts_mean,new_contacts_mean\n";
  convergence << "model,mesh,rotation,recorded_s,convergence\n";
  std::ofstream spectra;
  const bool any_2d = std::any_of(meshes.begin(), meshes.end(), [](const MeshTables& m) { return !m.map.one_dimensional; });
  if (any_2d) {
    spectra.open(report.output / "axial_spectrum.csv");
    spectra << std::setprecision(10) << "model,mesh,k,wavelength_mm,amplitude,relative_amplitude\n";
  }
  H5File out = H5File::create(report.output / "master_plate.h5");
  for (const MeshTables& mesh : meshes) {
    const PlateMap& map = mesh.map;
    std::vector<double> angle_deg, x_mm;
    for (std::size_t m = 0; m < map.masters(); ++m) {
      angle_deg.push_back(map.angle[m] * 180.0 / std::numbers::pi);
      x_mm.push_back(nominal_x_mm(map, m));
    }
    out.write("/" + mesh.name + "/angle_deg", angle_deg);
    out.write("/" + mesh.name + "/x_nominal_mm", x_mm);
    out.write("/" + mesh.name + "/radius_m", map.radius);
    out.write("/" + mesh.name + "/y_m", map.y);
    out.write("/" + mesh.name + "/facets", std::vector<std::int32_t>(map.count.begin(), map.count.end()));
    out.set_attribute("/" + mesh.name, "plates", static_cast<std::int64_t>(map.plates));
    out.set_attribute("/" + mesh.name, "one_dimensional", static_cast<std::int64_t>(map.one_dimensional));
    for (const std::string& model : report.models) {
      const std::string at = "/models/" + model + "/" + mesh.name + "/";
      const MasterStats rate = master_stats(map, in.read_doubles(at + "rate"));
      const std::vector<double> per_area = master_stats(map, in.read_doubles(at + "value_per_area")).mean;
      auto optional_mean = [&](const std::string& name) {
        return in.has(at + name) ? master_stats(map, in.read_doubles(at + name)).mean
                                 : std::vector<double>(map.masters(), NAN);
      };
      const std::vector<double> contacts = optional_mean("contacts"), new_contacts = optional_mean("new_contacts");
      for (std::size_t m = 0; m < map.masters(); ++m)
        csv << model << ',' << mesh.name << ',' << m << ',' << angle_deg[m] << ',' << x_mm[m] << ',' << map.radius[m]
            << ',' << map.y[m] << ',' << map.area[m] << ',' << map.count[m] << ',' << rate.mean[m] << ',' << rate.std[m] << ',' << rate.min[m] << ','
            << rate.max[m] << ',' << per_area[m] << ',' << contacts[m] << ',' << new_contacts[m] << '\n';
      const std::string group = "/" + mesh.name + "/" + model + "/";
      out.write(group + "rate_mean", rate.mean);
      out.write(group + "rate_std", rate.std);
      out.write(group + "rate_min", rate.min);
      out.write(group + "rate_max", rate.max);
      out.write(group + "value_per_area_mean", per_area);
      out.set_attribute("/" + mesh.name + "/" + model, "rate_unit", in.string_attribute("/models/" + model, "rate_unit"));
      out.set_attribute("/" + mesh.name + "/" + model, "recorded_s", in.double_attribute("/models/" + model, "recorded_s"));

      std::vector<double> c;
      int last_rotation = 0;
      if (in.has(at + "rotations/rate")) {
        const std::vector<double> recorded = in.read_doubles(at + "rotations/recorded_s");
        const auto rotations = rows_of(in.read_doubles(at + "rotations/rate", map.master.size()), map.master.size());
        std::vector<std::int32_t> index(rotations.size());
        std::iota(index.begin(), index.end(), 1);  // files of millsim before 0.1's rotation index: 1..K
        if (in.has(at + "rotations/index")) index = in.read_ints(at + "rotations/index");
        c = rate_convergence(map, rotations);
        if (!index.empty()) last_rotation = index.back();
        std::vector<double> master_rates;
        for (const auto& r : rotations) {
          const std::vector<double> mean = master_stats(map, r).mean;
          master_rates.insert(master_rates.end(), mean.begin(), mean.end());
        }
        out.write(group + "rotations/rate_mean", master_rates, map.masters());
        out.write(group + "rotations/convergence", c);
        for (std::size_t k = 0; k < c.size(); ++k)
          convergence << model << ',' << mesh.name << ',' << index[k + 1] << ',' << recorded[k + 1] << ',' << c[k] << '\n';
      }
      if (!map.one_dimensional) try {
        const AxialSpectrum spectrum = master_axial_spectrum(map, rate.mean);
        for (std::size_t k = 0; k < spectrum.amplitude.size(); ++k)
          spectra << model << ',' << mesh.name << ',' << k + 1 << ',' << 1e3 * spectrum.wavelength[k] << ','
                  << spectrum.amplitude[k] << ',' << spectrum.amplitude[k] / spectrum.mean << '\n';
        out.write(group + "axial/bin_mean", spectrum.bin_mean);
        out.write(group + "axial/wavelength_m", spectrum.wavelength);
        out.write(group + "axial/amplitude", spectrum.amplitude);
      } catch (const InputError& e) {
        report.lines.push_back(model + " on " + mesh.name + ": no axial spectrum (" + e.what() + ")");
      }
      const auto peak = std::max_element(rate.mean.begin(), rate.mean.end()) - rate.mean.begin();
      double mean = 0.0;
      for (double r : rate.mean) mean += r / static_cast<double>(map.masters());
      std::ostringstream line;
      line << std::setprecision(4) << model << " on " << mesh.name << ": mean " << mean << " W/m^2, peak "
           << rate.mean[static_cast<std::size_t>(peak)] << " W/m^2 at x = " << std::setprecision(3)
           << x_mm[static_cast<std::size_t>(peak)] << " mm";
      if (!c.empty()) line << std::setprecision(3) << ", convergence c_" << last_rotation << " = " << c.back();
      report.lines.push_back(line.str());
    }
  }
  if (!csv || !convergence || (any_2d && !spectra)) throw std::runtime_error("cannot write the wear report in " + report.output.string());
  return report;
}

}  // namespace millsim
