// What a run was made from, for the `scenario` topic and the first message of every bag: the
// resolved scenario YAML, the model files it names with their SHA-256, and which build ran it.
#pragma once

#include <string>
#include <vector>

#include "vehicle_track_dynamics/core/coupling/scenario.hpp"

namespace vtd {

/// One model file a scenario names.
struct ModelFileChecksum {
  std::string key;     ///< the scenario key naming it ("vehicle", "irregularity.file", ...)
  std::string path;    ///< as the loader resolved it (absolute)
  std::string sha256;  ///< SHA-256 of the file's bytes, 64 lowercase hex digits
};

struct ScenarioDescription {
  std::string yaml;  ///< Scenario::resolved_yaml
  /// vehicle, track, wheel_profile, rail_profile, then irregularity.file when the type is file.
  std::vector<ModelFileChecksum> files;
  std::string package_version;  ///< package.xml's <version>
  std::string git_commit;       ///< `git describe --always --dirty` at configure time
};

/// Describes a loaded scenario; reads each model file for its checksum (ConfigError naming a
/// file that cannot be read).
ScenarioDescription describeScenario(const Scenario& scenario);

/// SHA-256 of a file's bytes as lowercase hex (OpenSSL's EVP interface); ConfigError naming the
/// path when it cannot be read.
std::string sha256OfFile(const std::string& path);

/// The package version and the git commit this build was configured from ("unknown" when the
/// source tree was not a git checkout or git was missing).
const char* packageVersion();
const char* gitCommit();

}  // namespace vtd
