#include "vehicle_track_dynamics/core/coupling/scenario_description.hpp"

#include <openssl/evp.h>

#include <fstream>
#include <memory>

#include "vehicle_track_dynamics/core/common/errors.hpp"

// Passed by CMakeLists.txt to this file only, so that a new commit recompiles one file.
#ifndef VTD_PACKAGE_VERSION
#define VTD_PACKAGE_VERSION "unknown"
#endif
#ifndef VTD_GIT_COMMIT
#define VTD_GIT_COMMIT "unknown"
#endif

namespace vtd {

const char* packageVersion() { return VTD_PACKAGE_VERSION; }
const char* gitCommit() { return VTD_GIT_COMMIT; }

std::string sha256OfFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw ConfigError({path + ": cannot open file for its checksum"});
  const std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> context(EVP_MD_CTX_new(),
                                                                        EVP_MD_CTX_free);
  if (!context || EVP_DigestInit_ex(context.get(), EVP_sha256(), nullptr) != 1) {
    throw Error("OpenSSL cannot start a SHA-256 digest");
  }
  char buffer[1 << 16];
  while (file) {
    file.read(buffer, sizeof buffer);
    if (file.gcount() > 0 &&
        EVP_DigestUpdate(context.get(), buffer, static_cast<std::size_t>(file.gcount())) != 1) {
      throw Error("OpenSSL failed in a SHA-256 digest");
    }
  }
  if (file.bad()) throw ConfigError({path + ": read error while taking its checksum"});
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_DigestFinal_ex(context.get(), digest, &length) != 1) {
    throw Error("OpenSSL failed to finish a SHA-256 digest");
  }
  static const char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < length; ++i) {
    hex += kHex[digest[i] >> 4];
    hex += kHex[digest[i] & 0xf];
  }
  return hex;
}

ScenarioDescription describeScenario(const Scenario& scenario) {
  ScenarioDescription description;
  description.yaml = scenario.resolved_yaml;
  description.package_version = packageVersion();
  description.git_commit = gitCommit();
  std::vector<std::pair<const char*, const std::string*>> files = {
      {"vehicle", &scenario.vehicle_file},
      {"track", &scenario.track_file},
      {"wheel_profile", &scenario.wheel_profile_file},
      {"rail_profile", &scenario.rail_profile_file}};
  if (scenario.irregularity.type == IrregularityType::kFile) {
    files.emplace_back("irregularity.file", &scenario.irregularity.file);
  }
  ErrorCollector errors;
  for (const auto& [key, path] : files) {
    try {
      description.files.push_back({key, *path, sha256OfFile(*path)});
    } catch (const ConfigError& e) {
      for (const std::string& problem : e.problems()) errors.add(problem);
    }
  }
  errors.throwIfAny();
  return description;
}

}  // namespace vtd
