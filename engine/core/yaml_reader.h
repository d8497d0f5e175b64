#pragma once
// Strict reading of YAML settings files: every key must have a handler, and a wrong
// type or an unknown key is an InputError naming the file and the dotted field. For
// .cpp files only (it includes yaml-cpp).
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <functional>
#include <map>
#include <string>

#include "engine/core/file_exists.h"
#include "engine/core/error.h"

namespace sensable {

class YamlReader {
 public:
  using Handler = std::function<void(const YAML::Node&, const std::string&)>;

  // `what` names the kind of key in errors ("is not a <what>").
  YamlReader(std::string path, std::string what) : path_(std::move(path)), what_(std::move(what)) {}

  // Calls the handler of each key of `node` (a map), refusing keys without one.
  void map(const YAML::Node& node, const std::string& prefix, const std::map<std::string, Handler>& handlers) const {
    if (!node.IsMap()) fail(prefix, "must be a mapping");
    for (const auto& item : node) {
      const std::string key = keyName(item.first, prefix), field = prefix.empty() ? key : prefix + "." + key;
      const auto it = handlers.find(key);
      if (it == handlers.end()) fail(field, "is not a " + what_);
      it->second(item.second, field);
    }
  }
  // A mapping's key as a name; a list or a mapping in a key's place is refused.
  std::string keyName(const YAML::Node& key, const std::string& prefix) const {
    if (!key.IsScalar()) fail(prefix.empty() ? "(top level)" : prefix, "has a key that is not a plain name, at line " + std::to_string(key.Mark().line + 1));
    return key.Scalar();
  }
  template <class T>
  T get(const YAML::Node& node, const std::string& field) const {
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
      fail(field, "has the wrong type");
    }
  }
  [[noreturn]] void fail(const std::string& field, const std::string& problem) const { throw InputError(path_, field, problem); }
  const std::string& path() const { return path_; }

 private:
  std::string path_, what_;
};

// Parses a YAML file, turning a syntax error into a ParseError with its line.
inline YAML::Node loadYamlFile(const std::string& path, const std::string& what) {
  if (const char* problem = unreadableFileProblem(path)) throw InputError(path, what, problem);
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::ParserException& e) {
    throw ParseError(path, e.mark.line + 1, e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(path, what, e.msg);
  }
}

}  // namespace sensable
