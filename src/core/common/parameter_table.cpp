#include "vehicle_track_dynamics/core/common/parameter_table.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

namespace vtd {
namespace {

void flatten(const YAML::Node& node, const std::string& prefix, FlatDocument& document,
             ErrorCollector& errors) {
  const int line = node.Mark().line + 1;
  if (node.IsMap()) {
    for (const auto& item : node) {
      const std::string key = item.first.as<std::string>();
      flatten(item.second, prefix.empty() ? key : prefix + "." + key, document, errors);
    }
  } else if (node.IsScalar()) {
    document.entries[prefix] = FlatEntry{node.Scalar(), line};
  } else if (node.IsNull()) {
    errors.add(document.source + ":" + std::to_string(line) + ": key '" + prefix +
               "' has no value");
  } else {
    errors.add(document.source + ":" + std::to_string(line) + ": key '" + prefix +
               "' is a sequence; a scalar or a map is expected");
  }
}

}  // namespace

std::string locate(const FlatDocument& document, const std::string& key) {
  const auto found = document.entries.find(key);
  std::string where = document.source;
  if (found != document.entries.end() && found->second.line > 0) {
    where += ":" + std::to_string(found->second.line);
  } else if (found != document.entries.end() && found->second.line == kOverrideLine) {
    where += " (--set)";
  }
  return where + ": key '" + key + "'";
}

FlatDocument parseFlatYaml(const std::string& yaml_text, const std::string& source) {
  FlatDocument document;
  document.source = source;
  ErrorCollector errors;
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& error) {
    throw ConfigError(
        {source + ":" + std::to_string(error.mark.line + 1) + ": not valid YAML: " + error.msg});
  }
  if (!root.IsMap()) {
    throw ConfigError({source + ": the top level must be a map of keys"});
  }
  flatten(root, "", document, errors);
  errors.throwIfAny();
  return document;
}

FlatDocument loadFlatYaml(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw ConfigError({path + ": cannot open file"});
  std::ostringstream text;
  text << file.rdbuf();
  return parseFlatYaml(text.str(), path);
}

}  // namespace vtd
