// The package's layering (docs/ARCHITECTURE.md, "Layers and their rules"): each folder of the
// C++ tree may include only the folders its rule names. The test reads every header and source
// under include/ and src/ and fails on an include that breaks a rule, on a file of the core
// outside a domain folder, and on a friend declaration in the core. It checks itself on a
// forbidden include first.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const std::set<std::string> kCoreDomains = {"common",  "vehicle",     "track",
                                            "contact", "integration", "coupling"};

std::set<std::string> allCore() {
  std::set<std::string> all;
  for (const std::string& d : kCoreDomains) all.insert("core/" + d);
  return all;
}

std::set<std::string> join(std::set<std::string> a, const std::set<std::string>& b) {
  a.insert(b.begin(), b.end());
  return a;
}

// Folder -> the folders it may include. "msg" is the generated message headers.
const std::map<std::string, std::set<std::string>>& rules() {
  static const std::map<std::string, std::set<std::string>> table = {
      {"core/common", {"core/common"}},
      {"core/vehicle", {"core/common", "core/vehicle"}},
      {"core/track", {"core/common", "core/track"}},
      {"core/contact", {"core/common", "core/vehicle", "core/track", "core/contact"}},
      {"core/integration", {"core/common", "core/vehicle", "core/track", "core/integration"}},
      {"core/coupling", allCore()},
      {"validation", join(allCore(), {"validation"})},
      {"ros", join(allCore(), {"ros", "msg"})},
      {"tools", join(allCore(), {"validation", "ros", "tools", "msg"})},
  };
  return table;
}

// The folder of a file given relative to the package root, e.g. "src/core/track/x.cpp" ->
// "core/track", "include/vehicle_track_dynamics/ros/x.hpp" -> "ros"; "" for other files.
std::string folderOf(const std::string& relative) {
  static const std::regex pattern(
      R"(^(?:include/vehicle_track_dynamics|src)/(core/[a-z_]+|[a-z_]+)/[^/]+(?:/.*)?$)");
  std::smatch match;
  if (!std::regex_match(relative, match, pattern)) return "";
  return match[1];
}

// The folder an include names: "vehicle_track_dynamics/core/contact/fastsim.hpp" ->
// "core/contact"; "vehicle_track_dynamics/WheelsetStates.h" -> "msg"; "" for other headers.
std::string targetOf(const std::string& include) {
  static const std::regex core(R"(^vehicle_track_dynamics/(core/[a-z_]+)/[a-z_]+\.hpp$)");
  static const std::regex other(R"(^vehicle_track_dynamics/([a-z_]+)/.+$)");
  static const std::regex message(R"(^vehicle_track_dynamics/[A-Z][A-Za-z]*\.h$)");
  std::smatch match;
  if (std::regex_match(include, match, core)) return match[1];
  if (std::regex_match(include, match, message)) return "msg";
  if (std::regex_match(include, match, other)) return match[1];
  return include.rfind("vehicle_track_dynamics/", 0) == 0 ? "?" : "";
}

// Every include of `text` (the file `name` in `folder`) that the folder's rule forbids.
std::vector<std::string> violations(const std::string& name, const std::string& folder,
                                    const std::string& text) {
  static const std::regex include(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  std::vector<std::string> found;
  const auto rule = rules().find(folder);
  std::istringstream lines(text);
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number) {
    std::smatch match;
    if (!std::regex_search(line, match, include)) continue;
    const std::string target = targetOf(match[1]);
    if (target.empty()) continue;
    if (rule == rules().end() || rule->second.count(target) == 0) {
      found.push_back(name + ":" + std::to_string(number) + ": " + folder + " includes " +
                      std::string(match[1]) + " (" + target + ")");
    }
  }
  return found;
}

std::vector<fs::path> sources() {
  std::vector<fs::path> files;
  const fs::path root(VTD_SOURCE_DIR);
  for (const char* top : {"include", "src"}) {
    for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
      const std::string extension = entry.path().extension().string();
      if (entry.is_regular_file() && (extension == ".hpp" || extension == ".cpp")) {
        files.push_back(entry.path());
      }
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string read(const fs::path& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

std::string relativeName(const fs::path& path) {
  return fs::relative(path, fs::path(VTD_SOURCE_DIR)).generic_string();
}

TEST(Layering, TheCheckFindsAForbiddenInclude) {
  const std::string text =
      "#include <Eigen/Core>\n"
      "#include \"vehicle_track_dynamics/core/common/errors.hpp\"\n"
      "#include \"vehicle_track_dynamics/core/contact/wheel_rail_contact.hpp\"\n";
  const std::vector<std::string> found = violations("x.hpp", "core/track", text);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(
      found[0],
      "x.hpp:3: core/track includes vehicle_track_dynamics/core/contact/wheel_rail_contact.hpp"
      " (core/contact)");
  EXPECT_EQ(folderOf("src/core/track/track_model.cpp"), "core/track");
  EXPECT_EQ(folderOf("include/vehicle_track_dynamics/ros/bag_recorder.hpp"), "ros");
  EXPECT_EQ(targetOf("vehicle_track_dynamics/WheelsetStates.h"), "msg");
  EXPECT_EQ(violations("y.cpp", "ros", "#include \"vehicle_track_dynamics/tools/x.hpp\"\n").size(),
            1u);
}

TEST(Layering, EveryIncludeFollowsItsFoldersRule) {
  std::vector<std::string> found;
  int checked = 0;
  for (const fs::path& path : sources()) {
    const std::string name = relativeName(path);
    const std::string folder = folderOf(name);
    if (folder.empty()) continue;
    ++checked;
    const std::vector<std::string> more = violations(name, folder, read(path));
    found.insert(found.end(), more.begin(), more.end());
  }
  EXPECT_GT(checked, 50);
  for (const std::string& v : found) ADD_FAILURE() << v;
}

// The offline front end and its CSV writer hold outputs as OutputSinks and link no ROS: their
// includes are the tools rule without the ROS layer, the messages or any ROS package's header.
TEST(Layering, SimulateIsRosFree) {
  static const std::regex ros_header(R"(^\s*#\s*include\s*[<"](ros|rosbag|roscpp|std_msgs)/)");
  const std::set<std::string> allowed = join(allCore(), {"validation", "tools"});
  int checked = 0;
  for (const char* name : {"src/tools/simulate_tool.cpp", "src/tools/csv_writer.cpp",
                           "include/vehicle_track_dynamics/tools/simulate_tool.hpp",
                           "include/vehicle_track_dynamics/tools/csv_writer.hpp"}) {
    const std::string text = read(fs::path(VTD_SOURCE_DIR) / name);
    ASSERT_FALSE(text.empty()) << name;
    ++checked;
    std::istringstream lines(text);
    std::string line;
    static const std::regex include(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
    for (int number = 1; std::getline(lines, line); ++number) {
      std::smatch match;
      if (!std::regex_search(line, match, include)) continue;
      const std::string target = targetOf(match[1]);
      EXPECT_TRUE(target.empty() || allowed.count(target) == 1)
          << name << ":" << number << ": includes " << match[1] << " (" << target << ")";
      EXPECT_FALSE(std::regex_search(line, ros_header))
          << name << ":" << number << ": includes the ROS header " << match[1];
    }
  }
  EXPECT_EQ(checked, 4);
}

// Every file that ARCHITECTURE.md's "Where to change what" names exists: given with its folder
// (under the package, include/vehicle_track_dynamics/, src/ or the Python package's folder), or by
// its name alone somewhere in
// the tree. "x.hpp/.cpp" names both files.
TEST(Layering, TheTreeHasEveryFileTheChangeTableNames) {
  const fs::path root(VTD_SOURCE_DIR);
  const std::string doc = read(root / "docs" / "ARCHITECTURE.md");
  const size_t from = doc.find("## Where to change what");
  ASSERT_NE(from, std::string::npos);
  const std::string table = doc.substr(from, doc.find("\n## ", from + 1) - from);
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(root)) {
    if (entry.is_regular_file()) names.insert(entry.path().filename().string());
  }
  for (const char* top :
       {"include", "src", "test", "scripts", "config", "msg", "launch", "cmake"}) {
    for (const auto& entry : fs::recursive_directory_iterator(root / top)) {
      if (entry.is_regular_file()) names.insert(entry.path().filename().string());
    }
  }
  static const std::regex file(
      R"(`((?:[A-Za-z0-9_-]+/)*[A-Za-z0-9_-]+\.(hpp|cpp|py|yaml|msg|launch|txt|json|cmake))(/\.cpp)?`)");
  int named = 0;
  for (auto it = std::sregex_iterator(table.begin(), table.end(), file);
       it != std::sregex_iterator(); ++it) {
    std::vector<std::string> files = {(*it)[1]};
    if ((*it)[3].matched) files.push_back(files[0].substr(0, files[0].size() - 4) + ".cpp");
    for (const std::string& name : files) {
      ++named;
      const bool found = name.find('/') == std::string::npos
                             ? names.count(name) == 1
                             : fs::exists(root / name) ||
                                   fs::exists(root / "include/vehicle_track_dynamics" / name) ||
                                   fs::exists(root / "src" / name) ||
                                   fs::exists(root / "src/vehicle_track_dynamics" / name);
      EXPECT_TRUE(found) << "docs/ARCHITECTURE.md names " << name << ", which is not in the tree";
    }
  }
  EXPECT_GT(named, 30);
}

TEST(Layering, TheCoreIsSplitByDomainWithoutFriends) {
  static const std::regex friend_declaration(R"(^\s*friend\s+(class|struct)\b)");
  for (const fs::path& path : sources()) {
    const std::string name = relativeName(path);
    const std::string folder = folderOf(name);
    const bool in_core = name.rfind("src/core/", 0) == 0 ||
                         name.rfind("include/vehicle_track_dynamics/core/", 0) == 0;
    if (!in_core) continue;
    EXPECT_TRUE(rules().count(folder) == 1) << name << " is not in a domain folder of the core";
    std::istringstream lines(read(path));
    std::string line;
    for (int number = 1; std::getline(lines, line); ++number) {
      EXPECT_FALSE(std::regex_search(line, friend_declaration))
          << name << ":" << number << ": a friend declaration in the core";
    }
  }
}

}  // namespace
