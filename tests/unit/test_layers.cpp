// The layers' dependency rule (docs/decisions.md, "Two layers"; docs/architecture.md): the core
// includes only core headers; io only core and io; plugins only the installed headers (core and
// io); nothing below the application includes it; and within the application each room includes
// only its own and lower rooms' headers.
#include "../support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <regex>
#include <set>

using namespace test_support;

namespace {

struct Include {
  fs::path file;
  int line;
  std::string target;  ///< as written: <millsim/x.hpp> or "x.hpp"
};

std::vector<Include> includes_under(const fs::path& folder) {
  std::vector<Include> found;
  const std::regex include(R"(^\s*#\s*include\s*([<"][^>"]+[>"]))");
  for (const auto& item : fs::recursive_directory_iterator(folder)) {
    const std::string ext = item.path().extension().string();
    if (!item.is_regular_file() || (ext != ".cpp" && ext != ".hpp" && ext != ".in")) continue;
    std::ifstream in(item.path());
    int number = 0;
    for (std::string line; std::getline(in, line);) {
      ++number;
      std::smatch match;
      if (std::regex_search(line, match, include)) found.push_back({item.path(), number, match[1]});
    }
  }
  return found;
}

/// The millsim headers that `roots` provide, as they are included ("millsim/x.hpp").
std::set<std::string> headers_of(const std::vector<fs::path>& roots) {
  std::set<std::string> names{"millsim/version.hpp"};  // generated from the core's version.hpp.in
  for (const fs::path& root : roots)
    for (const auto& item : fs::recursive_directory_iterator(root))
      if (item.is_regular_file() && item.path().extension() == ".hpp")
        names.insert(fs::relative(item.path(), root).generic_string());
  return names;
}

/// Includes under `folder` of millsim headers outside `allowed`, of quoted files outside
/// `folder`, and of HDF5 or VTK headers when `libraries_forbidden`.
std::vector<std::string> violations(const fs::path& folder, const std::set<std::string>& allowed,
                                    bool libraries_forbidden) {
  std::vector<std::string> bad;
  const fs::path root = fs::weakly_canonical(folder);
  for (const Include& i : includes_under(folder)) {
    const std::string name = i.target.substr(1, i.target.size() - 2);
    const std::string where = i.file.string() + ":" + std::to_string(i.line) + ": " + i.target;
    if (i.target[0] == '"') {
      const fs::path resolved = fs::weakly_canonical(i.file.parent_path() / name);
      const std::string relative = fs::relative(resolved, root).generic_string();
      if (relative.rfind("..", 0) == 0) bad.push_back(where + " (a file outside " + folder.string() + ")");
    } else if (name.rfind("millsim/", 0) == 0 && !allowed.count(name)) {
      bad.push_back(where + " (not a header of this layer or below)");
    } else if (libraries_forbidden && (name.rfind("hdf5", 0) == 0 || name.rfind("H5", 0) == 0 ||
                                       name.rfind("vtk", 0) == 0)) {
      bad.push_back(where + " (HDF5 and VTK belong to io)");
    }
  }
  return bad;
}

std::string listed(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& line : lines) text += line + "\n";
  return text;
}

const fs::path framework = source_dir / "framework";
const fs::path core_headers = framework / "core" / "include";
const fs::path io_headers = framework / "io" / "include";
const fs::path app = framework / "app";

/// The application's rooms, lowest first (docs/architecture.md): a room may include the headers
/// of the rooms before it, never of those after it. The CLI (app/cli) sits above them all.
const std::vector<std::string> rooms{"scene", "files", "report", "wear", "run", "study", "sweep"};

/// The core's and io's headers and those of `rooms[0..last]`, as included ("millsim/app/scene/x.hpp").
std::set<std::string> headers_up_to(const fs::path& app_root, std::size_t last) {
  std::set<std::string> names = headers_of({core_headers, io_headers});
  for (std::size_t r = 0; r <= last; ++r) {
    const fs::path folder = app_root / "include" / "millsim" / "app" / rooms[r];
    if (!fs::exists(folder)) continue;
    for (const auto& item : fs::recursive_directory_iterator(folder))
      if (item.is_regular_file() && item.path().extension() == ".hpp")
        names.insert(fs::relative(item.path(), app_root / "include").generic_string());
  }
  return names;
}

/// Includes in each room's sources and headers of a later room's header, and folders that are
/// no room (a new room must take its place in `rooms`).
std::vector<std::string> room_violations(const fs::path& app_root) {
  std::vector<std::string> bad;
  for (const fs::path& parent : {app_root / "src", app_root / "include" / "millsim" / "app"}) {
    for (const auto& item : fs::directory_iterator(parent)) {
      const std::string name = item.path().filename().string();
      if (item.is_directory() && std::find(rooms.begin(), rooms.end(), name) == rooms.end())
        bad.push_back(item.path().string() + " (a folder that is no room of the application)");
      else if (!item.is_directory())
        bad.push_back(item.path().string() + " (a file outside the rooms)");
    }
  }
  for (std::size_t r = 0; r < rooms.size(); ++r) {
    const auto allowed = headers_up_to(app_root, r);
    for (const fs::path& folder : {app_root / "src" / rooms[r], app_root / "include" / "millsim" / "app" / rooms[r]}) {
      if (!fs::exists(folder)) continue;
      for (const std::string& line : violations(folder, allowed, false)) bad.push_back(line);
    }
  }
  return bad;
}

}  // namespace

TEST_CASE("core sources include only core headers", "[layers]") {
  const auto bad = violations(framework / "core", headers_of({core_headers}), true);
  INFO(listed(bad));
  CHECK(bad.empty());
}

TEST_CASE("io includes only core and io headers", "[layers]") {
  const auto bad = violations(framework / "io", headers_of({core_headers, io_headers}), false);
  INFO(listed(bad));
  CHECK(bad.empty());
}

TEST_CASE("plugins include only the installed headers, the core's and io's", "[layers]") {
  for (const fs::path folder : {source_dir / "plugins", source_dir / "docs" / "examples" / "out_of_tree_plugin"}) {
    const auto bad = violations(folder, headers_of({core_headers, io_headers}), false);
    INFO(listed(bad));
    CHECK(bad.empty());
  }
}

TEST_CASE("the layer check finds an application header, a plugin's file and HDF5 in a core file", "[layers]") {
  const fs::path fake = scratch_dir("layers_fake_core");
  fs::create_directories(fake / "src");
  write_text(fake / "src" / "kernel.cpp", "#include <millsim/scene.hpp>\n#include <millsim/app/report/report.hpp>\n"
                                          "#include \"../../plugins/detector/grid/grid.cpp\"\n#include <hdf5.h>\n"
                                          "#include \"local.hpp\"\n");
  write_text(fake / "src" / "local.hpp", "#pragma once\n");
  const auto bad = violations(fake, headers_of({core_headers}), true);
  INFO(listed(bad));
  REQUIRE(bad.size() == 3);
  CHECK_THAT(bad[0], Catch::Matchers::Contains("kernel.cpp:2: <millsim/app/report/report.hpp>"));
  CHECK_THAT(bad[1], Catch::Matchers::Contains("kernel.cpp:3:") && Catch::Matchers::Contains("a file outside"));
  CHECK_THAT(bad[2], Catch::Matchers::Contains("kernel.cpp:4: <hdf5.h>"));
}

TEST_CASE("each application room includes only its own and lower rooms' headers", "[layers]") {
  const auto bad = room_violations(app);
  INFO(listed(bad));
  CHECK(bad.empty());
}

TEST_CASE("the room check finds a higher room's header and a folder that is no room", "[layers]") {
  const fs::path fake = scratch_dir("layers_fake_app");
  for (const char* folder : {"src/scene", "src/report", "src/misc", "include/millsim/app/scene",
                             "include/millsim/app/report"})
    fs::create_directories(fake / folder);
  write_text(fake / "include/millsim/app/scene/bodies.hpp", "#pragma once\n");
  write_text(fake / "include/millsim/app/report/report.hpp", "#pragma once\n#include <millsim/app/scene/bodies.hpp>\n");
  write_text(fake / "src/scene/bodies.cpp", "#include <millsim/app/scene/bodies.hpp>\n#include <millsim/app/report/report.hpp>\n");
  write_text(fake / "src/report/report.cpp", "#include <millsim/app/report/report.hpp>\n#include <millsim/app/scene/bodies.hpp>\n");
  const auto bad = room_violations(fake);
  INFO(listed(bad));
  REQUIRE(bad.size() == 2);
  CHECK_THAT(bad[0], Catch::Matchers::Contains("misc") && Catch::Matchers::Contains("no room"));
  CHECK_THAT(bad[1], Catch::Matchers::Contains("bodies.cpp:2: <millsim/app/report/report.hpp>"));
}
