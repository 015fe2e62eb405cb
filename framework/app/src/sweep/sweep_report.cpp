// The sweep's index and comparison report: sweep.csv, sweep.h5 and report.md from the variants'
// own files (variant.json, each run's `millsim report` over the sweep's window, a study's study.csv).
#include <millsim/atomic_file.hpp>
#include <millsim/app/report/report.hpp>
#include <millsim/app/sweep/sweep.hpp>
#include <millsim/app/wear/wear_units.hpp>
#include <millsim/error.hpp>
#include <millsim/io/hdf5.hpp>

#include "sweep_internal.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

namespace millsim {

namespace fs = std::filesystem;
using namespace sweep_detail;

namespace {

/// The figures compared across variants, in the index's column order (with a standard error for
/// the powers); wear-model rates (wear_<model>_<rate unit>, e.g. wear_archard_W_m2) follow where
/// a run has them. carried_balls / carried_above_axis: `millsim report`'s count of the final
/// state's balls beyond the liner's innermost radius that move with the liner (all, and those
/// above the axis: carried round), so that a liner that locks balls shows in every comparison.
const std::vector<std::string>& fixed_figure_names() {
  static const std::vector<std::string> names{
      "drive_W", "dissipation_W", "normal_W", "tangential_W", "sliding_W", "clamp_W", "artificial_pct",
      "normal_share_pct", "tangential_share_pct", "sliding_share_pct", "clamp_share_pct", "shoulder_deg", "toe_deg",
      "carried_balls", "carried_above_axis", "min_height_mm", "worn_volume_m3", "profile_rms_mm"};
  return names;
}

struct Figure {
  double mean = NAN, error = NAN;
};

struct VariantRow {
  std::string name, status = "not run", message;
  int exit_code = no_exit_code;
  double wall_s = NAN;
  std::vector<std::string> values;  ///< per swept key, as the variant resolved it
  std::map<std::string, Figure> figures;
  std::map<std::string, std::string> units;  ///< of the wear figures (the fixed ones' units are in their names)
};

/// NODE and everything under it set to flow style, whatever style its source had: one line of text.
void set_flow_style(YAML::Node node) {
  if (node.IsMap()) {
    node.SetStyle(YAML::EmitterStyle::Flow);
    for (auto entry : node) set_flow_style(entry.second);
  } else if (node.IsSequence()) {
    node.SetStyle(YAML::EmitterStyle::Flow);
    for (auto element : node) set_flow_style(element);
  }
}

/// The value at a dotted key path of a YAML tree (numeric parts index lists), as flow text.
std::string value_at(const YAML::Node& tree, const std::string& key) {
  YAML::Node node;
  node.reset(tree);
  std::stringstream parts(key);
  for (std::string part; std::getline(parts, part, '.');) {
    if (node.IsSequence()) {
      char* end = nullptr;
      const unsigned long i = std::strtoul(part.c_str(), &end, 10);
      if (*end != '\0' || i >= node.size()) return "";
      node.reset(node[i]);  // reset: assignment would write into the tree
    } else if (node.IsMap() && node[part].IsDefined()) {
      node.reset(node[part]);
    } else {
      return "";
    }
  }
  if (node.IsScalar()) return node.Scalar();
  const YAML::Node flow = YAML::Clone(node);  // a block map of the base scenario would span lines of a table cell
  set_flow_style(flow);
  YAML::Emitter out;
  out << flow;
  return out.c_str();
}

/// Every wear model's rate averaged over every liner mesh's area (in the model's rate unit), from
/// the run's wear.h5.
void wear_figures(const fs::path& file, VariantRow& row) {
  const H5File in = H5File::open(file);
  for (const std::string& model : in.members("/models")) {
    const WearUnits units = wear_units(in.string_attribute("/models/" + model, "unit"));
    for (const std::string& mesh : in.members("/models/" + model)) {
      const std::vector<Vec3> x = in.read_vec3("/meshes/" + mesh + "/vertices");
      const std::vector<std::int32_t> t = in.read_ints("/meshes/" + mesh + "/triangles", 3);
      const std::vector<double> rate = in.read_doubles("/models/" + model + "/" + mesh + "/rate");
      double power = 0.0, area = 0.0;
      for (std::size_t f = 0; f < rate.size() && 3 * f + 2 < t.size(); ++f) {
        const Vec3& a = x[static_cast<std::size_t>(t[3 * f])];
        const double facet = 0.5 * (x[static_cast<std::size_t>(t[3 * f + 1])] - a).cross(x[static_cast<std::size_t>(t[3 * f + 2])] - a).norm();
        power += rate[f] * facet;
        area += facet;
      }
      const std::string column = "wear_" + model + (in.members("/models/" + model).size() > 1 ? "_" + mesh : "") + "_" + units.rate_suffix;
      row.figures[column] = {power / area, NAN};
      row.units[column] = units.rate;
    }
  }
}

/// sweep_units.csv: the unit of each wear column of sweep.csv (for plots and other readers).
void write_units_csv(const fs::path& file, const std::vector<VariantRow>& rows) {
  std::map<std::string, std::string> units;
  for (const VariantRow& r : rows) units.insert(r.units.begin(), r.units.end());
  std::ostringstream csv;
  csv << "column,unit\n";
  for (const auto& [column, unit] : units) csv << column << "," << unit << "\n";
  write_text_atomically(file, csv.str());
}

void run_figures(const fs::path& dir, const YAML::Node& info, VariantRow& row) {
  if (fs::exists(dir / "wear.h5")) wear_figures(dir / "wear.h5", row);  // first: a run without an energy recorder has them too
  ReportOptions options;
  options.from = info["report_from_s"].as<double>(-1.0);
  options.to = info["report_to_s"].as<double>(-1.0);
  const Report r = make_report(dir, options);
  auto power = [&](const std::string& column, const std::string& figure) {
    if (auto it = r.power.find(column); it != r.power.end()) row.figures[figure] = {it->second.mean, it->second.error};
  };
  for (const char* term : {"drive", "dissipation", "normal", "tangential", "sliding", "clamp"})
    power(std::string(term) + "_avg_W", std::string(term) + "_W");
  row.figures["artificial_pct"] = {r.artificial_pct.mean, r.artificial_pct.error};
  for (const auto& [term, share] : r.dissipation_share_pct) row.figures[term + "_share_pct"] = {share, NAN};
  if (r.has_density) {
    row.figures["shoulder_deg"] = {r.angles.shoulder_deg, NAN};
    row.figures["toe_deg"] = {r.angles.toe_deg, NAN};
  }
  if (r.has_final_state) {
    row.figures["carried_balls"] = {static_cast<double>(r.carried.carried), NAN};
    row.figures["carried_above_axis"] = {static_cast<double>(r.carried.carried_above_axis), NAN};
  }
  for (const std::string& note : r.notes) row.message += (row.message.empty() ? "" : "; ") + note;
}

/// A wear study's last liner: lowest point, worn volume and the last profile error it has.
void study_figures(const fs::path& dir, VariantRow& row) {
  const CsvColumns study = read_csv_columns(dir / "study.csv");
  const std::size_t last = study["hours"].size() - 1;
  row.figures["min_height_mm"] = {study["min_height_mm"][last], NAN};
  row.figures["worn_volume_m3"] = {study["worn_volume_m3"][last], NAN};
  for (std::size_t k = 0; k <= last; ++k)
    if (std::isfinite(study["rms_mm"][k])) row.figures["profile_rms_mm"] = {study["rms_mm"][k], NAN};
}

VariantRow read_row(const fs::path& out, const YAML::Node& info, const YAML::Node& variant) {
  VariantRow row;
  row.name = variant["name"].as<std::string>();
  const fs::path dir = variant_dir(out, row.name);
  const bool study = info["base_is_study"].as<bool>(false);
  const fs::path resolved = dir / (study ? "study.resolved.yaml" : "scenario.resolved.yaml");
  const YAML::Node tree = fs::exists(resolved) ? YAML::LoadFile(resolved.string()) : YAML::Node();
  for (const YAML::Node& key : info["keys"]) {
    const std::string k = key.as<std::string>();
    std::string text = tree.IsDefined() ? value_at(tree, k) : "";
    if (text.empty() && variant["values"][k].IsDefined()) text = value_at(variant["values"][k], "");
    row.values.push_back(text);
  }
  if (!fs::exists(dir / "variant.json")) return row;
  const YAML::Node record = YAML::LoadFile((dir / "variant.json").string());
  row.status = record["status"].as<std::string>("failed");
  if (row.status == "running") row.status = "interrupted";  // a record a variant starts with, never finished
  row.exit_code = record["exit_code"].as<int>(no_exit_code);
  row.message = record["message"].as<std::string>("");
  row.wall_s = record["wall_s"].IsNull() ? NAN : record["wall_s"].as<double>(NAN);
  if (row.status != "ok") return row;
  try {
    if (study) study_figures(dir, row);
    else run_figures(dir, info, row);
  } catch (const std::exception& e) {
    row.message += std::string(row.message.empty() ? "" : "; ") + "no figures: " + e.what();
  }
  return row;
}

/// A text field of the index, without the commas, quotes and line breaks a plain CSV reader splits on.
std::vector<std::string> figure_names(const std::vector<VariantRow>& rows) {
  std::vector<std::string> names = fixed_figure_names();
  std::set<std::string> wear;
  for (const VariantRow& r : rows)
    for (const auto& [name, figure] : r.figures)
      if (name.rfind("wear_", 0) == 0) wear.insert(name);
  names.insert(names.end(), wear.begin(), wear.end());
  return names;
}

std::string csv_field(const std::string& text) {
  std::string clean = text;
  for (char& c : clean) c = c == ',' ? ';' : c == '"' ? '\'' : c == '\n' ? ' ' : c;
  return clean;
}

std::string number_text(double v, int digits = 10) {
  if (!std::isfinite(v)) return "";
  std::ostringstream out;
  out << std::setprecision(digits) << v;
  return out.str();
}

void write_index_csv(const fs::path& file, const std::vector<std::string>& keys, const std::vector<VariantRow>& rows) {
  std::ostringstream csv;
  csv << "name,status,exit_code,wall_s";
  for (const std::string& key : keys) csv << "," << csv_field(key);
  for (const std::string& f : figure_names(rows)) csv << "," << f << "," << f << "_err";
  csv << ",message\n";
  for (const VariantRow& r : rows) {
    csv << csv_field(r.name) << "," << r.status << "," << r.exit_code << "," << number_text(r.wall_s);
    for (const std::string& v : r.values) csv << "," << csv_field(v);
    for (const std::string& f : figure_names(rows)) {
      const auto it = r.figures.find(f);
      csv << "," << (it == r.figures.end() ? "" : number_text(it->second.mean)) << ","
          << (it == r.figures.end() ? "" : number_text(it->second.error));
    }
    csv << "," << csv_field(r.message) << "\n";
  }
  write_text_atomically(file, csv.str());
}

/// Text as an HDF5 byte dataset (attributes stop at 64 KiB; a large sweep's names would not fit).
void write_text_dataset(H5File& h5, const std::string& name, const std::string& text) {
  h5.write(name, std::vector<std::uint8_t>(text.begin(), text.end()));
}

void write_index_h5(const fs::path& file, const std::vector<std::string>& keys, const std::vector<VariantRow>& rows) {
  write_atomically(file, [&](const fs::path& temporary) {
    H5File h5 = H5File::create(temporary);
    h5.set_attribute("/", "format", std::string("millsim-sweep-index"));
    std::string names, statuses;
    std::vector<std::int32_t> codes;
    std::vector<double> walls;
    for (const VariantRow& r : rows) {
      names += r.name + "\n";
      statuses += r.status + "\n";
      codes.push_back(r.exit_code);
      walls.push_back(r.wall_s);
    }
    write_text_dataset(h5, "/names", names);  // UTF-8, one per line, in the rows' order
    write_text_dataset(h5, "/status", statuses);
    h5.write("/exit_code", codes);
    h5.write("/wall_s", walls);
    for (std::size_t k = 0; k < keys.size(); ++k) {
      std::vector<double> numeric;
      std::string text;
      for (const VariantRow& r : rows) {
        char* end = nullptr;
        const double v = std::strtod(r.values[k].c_str(), &end);
        numeric.push_back(end != r.values[k].c_str() && *end == '\0' ? v : NAN);
        text += r.values[k] + "\n";
      }
      h5.write("/values/" + keys[k], numeric);  // NaN where the value is not a number
      write_text_dataset(h5, "/values_text/" + keys[k], text);
    }
    for (const std::string& f : figure_names(rows)) {
      std::vector<double> mean, error;
      for (const VariantRow& r : rows) {
        const auto it = r.figures.find(f);
        mean.push_back(it == r.figures.end() ? NAN : it->second.mean);
        error.push_back(it == r.figures.end() ? NAN : it->second.error);
      }
      h5.write("/figures/" + f, mean);
      h5.write("/figures/" + f + "_err", error);
    }
  });
}

std::string cell(const VariantRow& r, const std::string& figure, int digits, double scale = 1.0) {
  const auto it = r.figures.find(figure);
  if (it == r.figures.end() || !std::isfinite(it->second.mean)) return "-";
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << scale * it->second.mean;
  if (std::isfinite(it->second.error)) out << " +- " << scale * it->second.error;
  return out.str();
}

/// "carried (above the axis)": both counts in one cell.
std::string carried_cell(const VariantRow& r) {
  const auto all = r.figures.find("carried_balls"), above = r.figures.find("carried_above_axis");
  if (all == r.figures.end() || above == r.figures.end()) return "-";
  return number_text(all->second.mean) + " (" + number_text(above->second.mean) + ")";
}

std::string markdown_table(const std::vector<std::string>& keys, const std::vector<VariantRow>& rows, bool study) {
  const std::vector<std::pair<std::string, std::string>> columns =
      study ? std::vector<std::pair<std::string, std::string>>{{"min_height_mm", "lowest point (mm)"},
                                                               {"worn_volume_m3", "worn volume per plate (cm^3)"},
                                                               {"profile_rms_mm", "last profile RMS error (mm)"}}
            : std::vector<std::pair<std::string, std::string>>{{"drive_W", "drive power (W)"},
                                                               {"normal_share_pct", "normal %"},
                                                               {"tangential_share_pct", "tangential %"},
                                                               {"sliding_share_pct", "sliding %"},
                                                               {"artificial_pct", "artificial %"},
                                                               {"shoulder_deg", "shoulder (deg)"},
                                                               {"toe_deg", "toe (deg)"},
                                                               {"carried_balls", "carried balls (above the axis)"}};
  std::ostringstream t;
  t << "| variant |";
  for (const std::string& k : keys) t << " " << k << " |";
  for (const auto& c : columns) t << " " << c.second << " |";
  t << " status | wall (min) |\n|---|";
  for (std::size_t k = 0; k < keys.size() + columns.size() + 2; ++k) t << "---|";
  t << "\n";
  for (const VariantRow& r : rows) {
    t << "| " << r.name << " |";
    for (const std::string& v : r.values) t << " " << v << " |";
    for (const auto& c : columns)
      t << " "
        << (c.first == "worn_volume_m3"  ? cell(r, c.first, 1, 1e6)
            : c.first == "carried_balls" ? carried_cell(r)
                                         : cell(r, c.first, c.first == "drive_W" ? 1 : 2))
        << " |";
    t << " " << r.status << (r.status == "failed" ? " (exit " + std::to_string(r.exit_code) + ")" : "") << " | "
      << (std::isfinite(r.wall_s) ? number_text(r.wall_s / 60.0, 3) : "-") << " |\n";
  }
  return t.str();
}

}  // namespace

std::vector<std::string> report_sweep(const fs::path& out) {
  const fs::path info_file = out / "sweep_info.yaml";
  if (!fs::exists(info_file))
    throw InputError(out.string() + ": not a sweep folder (no sweep_info.yaml; `millsim run SWEEP.yaml` writes one)");
  const YAML::Node info = YAML::LoadFile(info_file.string());
  const std::vector<std::string> keys = info["keys"].as<std::vector<std::string>>();
  const bool study = info["base_is_study"].as<bool>(false);
  std::vector<VariantRow> rows;
  int ok = 0, failed = 0, not_run = 0;
  double wall = 0.0;
  for (const YAML::Node& v : info["variants"]) {
    rows.push_back(read_row(out, info, v));
    const VariantRow& r = rows.back();
    if (r.status == "ok") ++ok;
    else if (r.status == "failed") ++failed;
    else ++not_run;
    if (std::isfinite(r.wall_s)) wall += r.wall_s;
  }
  write_index_csv(out / "sweep.csv", keys, rows);
  write_units_csv(out / "sweep_units.csv", rows);
  write_index_h5(out / "sweep.h5", keys, rows);
  std::ostringstream md;
  const double from = info["report_from_s"].as<double>(-1.0), to = info["report_to_s"].as<double>(-1.0);
  md << "# Sweep " << info["name"].as<std::string>() << "\n\nBase: `" << info["base"].as<std::string>() << "`. " << rows.size()
     << " variants: " << ok << " ok, " << failed << " failed, " << not_run << " not run or interrupted; " << number_text(wall / 3600.0, 3)
     << " h of wall time in all (each variant's own, variant.json).";
  if (!study)
    md << " Averages from " << (from >= 0.0 ? "t = " + number_text(from, 6) + " s" : std::string("the detected steady state")) << " to "
       << (to >= 0.0 ? number_text(to, 6) + " s" : std::string("the run's end"))
       << " (`millsim report` of each variant, its standard error by batch means).";
  md << " Index: sweep.csv, sweep.h5.\n\n" << markdown_table(keys, rows, study) << "\n";
  for (const VariantRow& r : rows)
    if (r.status == "failed" || !r.message.empty()) md << "- " << r.name << ": " << r.message << "\n";
  md << "\nThe figures against the grid's main axis (sweep.png, tools/sweep/plot_sweep.py):\n\n![figures](sweep.png)\n";
  if (!study)
    md << "\nWhere the energy goes (the dissipation shares of the table, stacked per variant):\n\n![dissipation shares](shares.png)\n"
       << "\nThe density-limit contours of every variant:\n\n![density-limit contours](contours.png)\n";
  write_text_atomically(out / "report.md", md.str());
  return {"sweep report: " + (out / "report.md").string() + " (" + std::to_string(ok) + " ok, " + std::to_string(failed) +
              " failed, " + std::to_string(not_run) + " not run or interrupted); index: sweep.csv, sweep.h5"};
}

}  // namespace millsim
