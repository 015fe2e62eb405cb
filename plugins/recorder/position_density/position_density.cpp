// Recorder `position_density`: the position density of docs/mills.md#outputs-of-a-mill-run - at every sample, the balls
// whose centre projects into each cell of a grid in the x-z plane (the mill's cross-section, over
// the shell diameter) and of a top view in x-y - summed per time block, so that `millsim report`
// can average over any steady window made of whole blocks without storing positions. Blocks
// start at multiples of `block` seconds of the simulated time (restarts line up); the file
// (HDF5, no timestamps) is written at the end: /blocks/NNNN/{xz,xy} counts summed over the
// block's samples, with the block's start_s, end_s and samples as attributes.
#include <millsim/atomic_file.hpp>
#include <millsim/io/hdf5.hpp>
#include <millsim/plugin.hpp>
#include <millsim/recording.hpp>

#include <cmath>
#include <cstdio>

namespace millsim::plugins {

namespace {

/// The grids' extent: x and z over the shell diameter about the axis, y over the mill's length.
struct Extent {
  double x_centre = 0.0, z_centre = 0.0, half_width = 0.0, y_low = 0.0, y_high = 0.0;
  int cells = 150, y_cells = 0;
};

double derived_or(const Scene& scene, const std::string& key, double fallback) {
  auto it = scene.derived.find(key);
  return it == scene.derived.end() ? fallback : it->second;
}

/// The mill bodies of the scene (those that derived a shell diameter).
std::vector<std::string> mill_names(const Scene& scene) {
  const std::string suffix = ".shell_diameter_m";
  std::vector<std::string> names;
  for (const auto& [key, value] : scene.derived)
    if (key.size() > suffix.size() && key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0)
      names.push_back(key.substr(0, key.size() - suffix.size()));
  return names;
}

/// The `mill` parameter, or the scene's only mill body.
std::string chosen_mill(const Params& p, const Scene& scene) {
  if (p.has("mill")) return p.string("mill");
  const std::vector<std::string> names = mill_names(scene);
  return names.size() == 1 ? names.front() : std::string();
}

Extent extent_from(const Params& p, const Scene& scene) {
  const std::string mill = chosen_mill(p, scene);
  Extent e;
  e.x_centre = p.number("x_centre");
  e.z_centre = p.number("z_centre");
  e.half_width = 0.5 * (p.has("diameter") ? p.number("diameter") : derived_or(scene, mill + ".shell_diameter_m", 0.0));
  const double length = derived_or(scene, mill + ".length_m", 0.0), y = derived_or(scene, mill + ".y_centre_m", 0.0);
  e.y_low = p.has("y_low") ? p.number("y_low") : y - 0.5 * length;
  e.y_high = p.has("y_high") ? p.number("y_high") : y + 0.5 * length;
  e.cells = static_cast<int>(p.integer("cells"));
  e.y_cells = std::max(1, static_cast<int>(std::lround(e.cells * (e.y_high - e.y_low) / (2.0 * e.half_width))));
  return e;
}

struct Block {
  long index = 0;
  int samples = 0;
  std::vector<double> xz, xy;  // row-major: z (or y) rows, x columns
};

}  // namespace

class PositionDensity final : public Recorder {
 public:
  explicit PositionDensity(const PluginArgs& args)
      : schedule_(args.params.number("interval")), block_length_(args.params.number("block")),
        file_(args.output_dir / args.params.string("file")), extent_(extent_from(args.params, args.scene)) {}

  void record(const Scene& scene, const ContactList&, const StepContext& step) override {
    if (!schedule_.due(step)) return;
    const long index = static_cast<long>(std::floor(step.time / block_length_ + 1e-9));
    if (blocks_.empty() || blocks_.back().index != index) start_block(index);
    Block& block = blocks_.back();
    ++block.samples;
    const Extent& e = extent_;
    const double cell = 2.0 * e.half_width / e.cells, y_cell = (e.y_high - e.y_low) / e.y_cells;
    for (const Vec3& x : scene.spheres.x) {
      const long i = std::lround(std::floor((x.x() - e.x_centre + e.half_width) / cell));
      const long k = std::lround(std::floor((x.z() - e.z_centre + e.half_width) / cell));
      const long j = std::lround(std::floor((x.y() - e.y_low) / y_cell));
      if (i < 0 || i >= e.cells) continue;
      if (k >= 0 && k < e.cells) block.xz[static_cast<std::size_t>(k * e.cells + i)] += 1.0;
      if (j >= 0 && j < e.y_cells) block.xy[static_cast<std::size_t>(j * e.cells + i)] += 1.0;
    }
  }

  void finish() override {
    write_atomically(file_, [&](const std::filesystem::path& temporary) { write(temporary); });
  }

  // the blocks so far are the state: the file is written at the end
  PluginState save_state() const override {
    PluginState state;
    schedule_.save(state);
    std::vector<double>&index = state["block_index"], &samples = state["block_samples"], &xz = state["xz"], &xy = state["xy"];
    for (const Block& block : blocks_) {
      index.push_back(static_cast<double>(block.index));
      samples.push_back(block.samples);
      xz.insert(xz.end(), block.xz.begin(), block.xz.end());
      xy.insert(xy.end(), block.xy.begin(), block.xy.end());
    }
    return state;
  }
  void restore_state(const PluginState& state) override {
    schedule_.restore(state);
    const std::vector<double>& index = saved_values(state, "block_index");
    const std::vector<double>& samples = saved_values(state, "block_samples", index.size());
    const std::size_t xz_size = static_cast<std::size_t>(extent_.cells) * extent_.cells;
    const std::size_t xy_size = static_cast<std::size_t>(extent_.y_cells) * extent_.cells;
    const std::vector<double>& xz = saved_values(state, "xz", index.size() * xz_size);
    const std::vector<double>& xy = saved_values(state, "xy", index.size() * xy_size);
    blocks_.clear();
    for (std::size_t b = 0; b < index.size(); ++b) {
      start_block(static_cast<long>(index[b]));
      blocks_.back().samples = static_cast<int>(samples[b]);
      std::copy_n(xz.begin() + static_cast<std::ptrdiff_t>(b * xz_size), xz_size, blocks_.back().xz.begin());
      std::copy_n(xy.begin() + static_cast<std::ptrdiff_t>(b * xy_size), xy_size, blocks_.back().xy.begin());
    }
  }

 private:
  void write(const std::filesystem::path& file) const {
    H5File h5 = H5File::create(file);
    const Extent& e = extent_;
    h5.set_attribute("/", "format", std::string("millsim-position-density"));
    h5.set_attribute("/", "x_min_m", e.x_centre - e.half_width);
    h5.set_attribute("/", "x_max_m", e.x_centre + e.half_width);
    h5.set_attribute("/", "z_min_m", e.z_centre - e.half_width);
    h5.set_attribute("/", "z_max_m", e.z_centre + e.half_width);
    h5.set_attribute("/", "y_min_m", e.y_low);
    h5.set_attribute("/", "y_max_m", e.y_high);
    h5.set_attribute("/", "cells", static_cast<std::int64_t>(e.cells));
    h5.set_attribute("/", "y_cells", static_cast<std::int64_t>(e.y_cells));
    h5.set_attribute("/", "block_s", block_length_);
    for (const Block& block : blocks_) {
      char name[32];
      std::snprintf(name, sizeof name, "/blocks/%06ld", block.index);
      h5.write(std::string(name) + "/xz", block.xz, static_cast<std::size_t>(e.cells));
      h5.write(std::string(name) + "/xy", block.xy, static_cast<std::size_t>(e.cells));
      h5.set_attribute(name, "start_s", block.index * block_length_);
      h5.set_attribute(name, "end_s", (block.index + 1) * block_length_);
      h5.set_attribute(name, "samples", static_cast<std::int64_t>(block.samples));
    }
  }

  void start_block(long index) {
    Block block;
    block.index = index;
    block.xz.assign(static_cast<std::size_t>(extent_.cells) * extent_.cells, 0.0);
    block.xy.assign(static_cast<std::size_t>(extent_.y_cells) * extent_.cells, 0.0);
    blocks_.push_back(std::move(block));
  }

  RecordSchedule schedule_;
  double block_length_;
  std::filesystem::path file_;
  Extent extent_;
  std::vector<Block> blocks_;
};

namespace {


void check(const Params& p, const Scene& scene, Diagnostics& diagnostics) {
  const std::string mill = chosen_mill(p, scene);
  if (!p.has("diameter") && scene.derived.count(mill + ".shell_diameter_m") == 0) {
    std::string known;
    for (const std::string& name : mill_names(scene)) known += (known.empty() ? "" : ", ") + name;
    diagnostics.add(p.location("mill"), join_path(p.path(), "mill"),
                    (!p.has("mill") ? std::string("no single mill body") : "no mill body named '" + mill + "'") +
                        " to take the extent from (mill bodies: " + (known.empty() ? "none" : known) +
                        "): name the mill, or give diameter (and y_low, y_high for the top view)");
  }
  if (!p.has("diameter")) return;
  for (const char* key : {"y_low", "y_high"})
    if (!p.has(key) && scene.derived.count(mill + ".length_m") == 0)
      diagnostics.add(p.location("diameter"), join_path(p.path(), key), std::string("give ") + key +
                                                                           " for the top view (no mill body to take it from)");
  if (p.has("y_low") && p.has("y_high") && !(p.number("y_high") > p.number("y_low")))
    diagnostics.add(p.location("y_high"), join_path(p.path(), "y_high"), "y_high must be greater than y_low");
}

const PluginInfo& info() {
  static const PluginInfo plugin_info{
      .kind = PluginKind::recorder,
      .name = "position_density",
      .summary = "position density of the balls (docs/mills.md#outputs-of-a-mill-run): counts per cell of an x-z grid over the shell diameter and an x-y "
      "top view, summed per time block for `millsim report`",
      .params = {ParamSpec::number("interval", "s", "time between samples (the first is at the start)").positive(),
       ParamSpec::number("block", "s", "the counts are summed per block of this length; a report's window is made of "
                                       "whole blocks")
           .with_default("0.25")
           .positive(),
       ParamSpec::integer("cells", "cells along x and z (the top view gets as many along x)").with_default("150").at_least(2),
       ParamSpec::string("mill", "the mill body whose shell diameter and length set the extent (default: the only one)")
           .with_default("null"),
       ParamSpec::number("diameter", "m", "extent in x and z instead of the mill's shell diameter").with_default("null").positive(),
       ParamSpec::number("x_centre", "m", "x of the grid's centre (the mill axis)").with_default("0"),
       ParamSpec::number("z_centre", "m", "z of the grid's centre (the mill axis)").with_default("0"),
       ParamSpec::number("y_low", "m", "top view's lower y (default: the mill's)").with_default("null"),
       ParamSpec::number("y_high", "m", "top view's upper y (default: the mill's)").with_default("null"),
       ParamSpec::string("file", "file name in the output folder").with_default("position_density.h5")},
      .create = &make_plugin<PositionDensity>,
      .check = &check};
  return plugin_info;
}

}  // namespace
}  // namespace millsim::plugins

MILLSIM_PLUGIN(millsim::plugins::info)
