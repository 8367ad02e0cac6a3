#include "strict_yaml.hpp"

#include <cmath>
#include <filesystem>
#include <inswb/devices/error.hpp>
#include <string>
#include <utility>
#include <vector>

namespace inswb::app::detail {

YAML::Node load_yaml(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path.string(), 0, 0, "is a folder, not a file");
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path.string(), 0, 0, "no such file");
  try {
    return YAML::LoadFile(path.string());
  } catch (const YAML::Exception& e) {
    throw InputError(path.string(), e.mark.line + 1, e.mark.column + 1, "YAML syntax: " + e.msg);
  }
}

StrictMap::StrictMap(const YAML::Node& node, std::string file, std::string context,
                     const std::vector<const char*>& allowed)
    : node_(node), file_(std::move(file)), where_(std::move(context)) {
  if (!node_.IsMap())
    fail(node_, (where_.empty() ? std::string("the document") : "'" + where_ + "'") + " must be a mapping");
  std::vector<std::pair<std::string, YAML::Mark>> seen;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    // yaml-cpp keeps both entries of a repeated key and answers the first: the second would be
    // silently ignored.
    for (const auto& [k, mark] : seen)
      if (k == key)
        fail(kv.first,
             "duplicated key '" + where(key.c_str()) + "' (first at line " + std::to_string(mark.line + 1) + ")");
    seen.emplace_back(key, kv.first.Mark());
    bool ok = false;
    for (const char* a : allowed) ok = ok || key == a;
    if (ok) continue;
    std::string valid;
    for (const char* a : allowed) valid += (valid.empty() ? "" : ", ") + std::string(a);
    fail(kv.first, "unknown key '" + where(key.c_str()) + "'; valid keys here: " + valid);
  }
}

void StrictMap::fail(const YAML::Node& at, const std::string& reason) const {
  const auto m = at.Mark();
  throw InputError(file_, m.line >= 0 ? m.line + 1 : 0, m.column >= 0 ? m.column + 1 : 0, reason);
}

bool StrictMap::has(const char* key) const { return static_cast<bool>(node_[key]); }

std::optional<double> StrictMap::number_opt(const char* key) const {
  const YAML::Node n = node_[key];
  if (!n) return std::nullopt;
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) fail(n, "'" + where(key) + "' must be a finite number");
    return v;
  } catch (const YAML::Exception&) {
    fail(n, "'" + where(key) + "' must be a number");
  }
}

double StrictMap::number(const char* key) const {
  const auto v = number_opt(key);
  if (!v) fail(node_, "missing key '" + where(key) + "'");
  return *v;
}

std::optional<std::string> StrictMap::text_opt(const char* key) const {
  const YAML::Node n = node_[key];
  if (!n) return std::nullopt;
  if (!n.IsScalar()) fail(n, "'" + where(key) + "' must be a single word");
  return n.as<std::string>();
}

std::string StrictMap::text(const char* key) const {
  const auto v = text_opt(key);
  if (!v) fail(node_, "missing key '" + where(key) + "'");
  return *v;
}

std::optional<std::vector<double>> StrictMap::list_opt(const char* key) const {
  const YAML::Node n = node_[key];
  if (!n) return std::nullopt;
  if (!n.IsSequence()) fail(n, "'" + where(key) + "' must be a list of numbers");
  std::vector<double> v;
  for (const auto& x : n) {
    try {
      v.push_back(x.as<double>());
    } catch (const YAML::Exception&) {
      fail(x, "'" + where(key) + "' must be a list of numbers");
    }
  }
  return v;
}

std::optional<Eigen::Vector3d> StrictMap::vec3_opt(const char* key) const {
  const auto v = list_opt(key);
  if (!v) return std::nullopt;
  if (v->size() != 3) fail(node_[key], "'" + where(key) + "' must have 3 numbers (x, y, z)");
  return Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
}

std::optional<Eigen::Matrix3d> StrictMap::mat3_opt(const char* key) const {
  const YAML::Node n = node_[key];
  if (!n) return std::nullopt;
  if (!n.IsSequence() || n.size() != 3)
    fail(n, "'" + where(key) + "' must be a 3x3 matrix: three rows of three numbers");
  Eigen::Matrix3d m;
  for (std::size_t i = 0; i < 3; ++i) {
    if (!n[i].IsSequence() || n[i].size() != 3) fail(n[i], "'" + where(key) + "': each row needs three numbers");
    for (std::size_t j = 0; j < 3; ++j) {
      try {
        m(static_cast<int>(i), static_cast<int>(j)) = n[i][j].as<double>();
      } catch (const YAML::Exception&) {
        fail(n[i][j], "'" + where(key) + "' must hold numbers");
      }
    }
  }
  return m;
}

std::optional<StrictMap> StrictMap::map_opt(const char* key, std::initializer_list<const char*> allowed) const {
  const YAML::Node n = node_[key];
  if (!n) return std::nullopt;
  return StrictMap(n, file_, where(key), allowed);
}

}  // namespace inswb::app::detail
