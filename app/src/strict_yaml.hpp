#pragma once
// Private: a YAML mapping that knows its valid keys and reports problems as InputError with the
// file, line and column of the offending node.
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <filesystem>
#include <initializer_list>
#include <inswb/app/text.hpp>
#include <inswb/devices/error.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace inswb::app::detail {

/// Runs a loader; a yaml-cpp exception that escapes the strict checks (a value of the wrong kind
/// deep in a node, found by fuzzing) becomes an InputError at its mark.
template <typename F>
auto yaml_guard(const std::filesystem::path& path, F&& load) -> decltype(load()) {
  try {
    return load();
  } catch (const YAML::Exception& e) {
    throw InputError(path.string(), e.mark.line >= 0 ? e.mark.line + 1 : 0, e.mark.column >= 0 ? e.mark.column + 1 : 0,
                     "YAML: " + e.msg);
  }
}

class StrictMap {
 public:
  /// Throws InputError when `node` is not a mapping or holds a key outside `allowed`.
  StrictMap(const YAML::Node& node, std::string file, std::string where, std::initializer_list<const char*> allowed)
      : StrictMap(node, std::move(file), std::move(where), std::vector<const char*>(allowed)) {}
  StrictMap(const YAML::Node& node, std::string file, std::string where, const std::vector<const char*>& allowed);

  bool has(const char* key) const;
  double number(const char* key) const;  // required
  std::optional<double> number_opt(const char* key) const;
  std::string text(const char* key) const;  // required
  std::optional<std::string> text_opt(const char* key) const;
  std::optional<Eigen::Vector3d> vec3_opt(const char* key) const;
  std::optional<Eigen::Matrix3d> mat3_opt(const char* key) const;
  std::optional<std::vector<double>> list_opt(const char* key) const;
  std::optional<StrictMap> map_opt(const char* key, std::initializer_list<const char*> allowed) const;
  YAML::Node node(const char* key) const { return node_[key]; }
  const std::string& file() const { return file_; }
  std::string where(const char* key) const { return where_.empty() ? key : where_ + "." + key; }
  [[noreturn]] void fail(const YAML::Node& at, const std::string& reason) const;

 private:
  YAML::Node node_;
  std::string file_, where_;
};

/// Loads a YAML file; syntax errors become InputError file:line:column.
YAML::Node load_yaml(const std::filesystem::path& path);

}  // namespace inswb::app::detail
