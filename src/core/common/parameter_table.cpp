#include "vehicle_track_dynamics/core/common/parameter_table.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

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

/// Dotted keys as a tree: a scalar leaf or a map of children.
struct KeyTree {
  const FlatEntry* scalar = nullptr;
  std::map<std::string, KeyTree> children;
};

void emitTree(const KeyTree& tree, YAML::Emitter& out) {
  out << YAML::BeginMap;
  for (const auto& [key, child] : tree.children) {
    out << YAML::Key << key << YAML::Value;
    if (child.scalar) {
      out << child.scalar->text;
    } else {
      emitTree(child, out);
    }
  }
  out << YAML::EndMap;
}

}  // namespace

std::string emitFlatYaml(const FlatDocument& document) {
  KeyTree root;
  ErrorCollector errors;
  for (const auto& [key, entry] : document.entries) {
    KeyTree* node = &root;
    std::size_t begin = 0;
    for (;;) {
      const std::size_t dot = key.find('.', begin);
      node = &node->children[key.substr(begin, dot - begin)];
      if (dot == std::string::npos) break;
      begin = dot + 1;
    }
    node->scalar = &entry;
  }
  // A leaf with children (keys "a" and "a.b") has no YAML form.
  std::vector<std::pair<std::string, const KeyTree*>> pending = {{"", &root}};
  while (!pending.empty()) {
    const auto [prefix, tree] = pending.back();
    pending.pop_back();
    for (const auto& [key, child] : tree->children) {
      const std::string full = prefix.empty() ? key : prefix + "." + key;
      if (child.scalar && !child.children.empty()) {
        errors.add(locate(document, full) + ": has both a value and keys below it");
      }
      pending.emplace_back(full, &child);
    }
  }
  errors.throwIfAny();
  YAML::Emitter out;
  emitTree(root, out);
  return std::string(out.c_str()) + "\n";
}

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
