#pragma once
// Private: the result files of a folder (DESIGN "Command line and files"), read as they are.
#include <filesystem>
#include <inswb/devices/error.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace inswb::report::detail {

/// A result CSV: '#' provenance lines, a header, numbers; an empty field is NaN.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> columns;
  bool has(const std::string& name) const;
  const std::vector<double>& col(const std::string& name) const;  // throws std::out_of_range
};
/// InputError "file:line: reason" for a malformed file.
Csv read_csv(const std::filesystem::path& path);

struct Results {
  std::filesystem::path dir;
  std::optional<nlohmann::json> noise, accel, gyro, alignment, inspect;
  std::optional<nlohmann::json> history;   // history.json: the unit's sessions (inswb run)
  std::optional<nlohmann::json> thermal;   // thermal_calibration.json (inswb calibrate thermal)
  std::optional<nlohmann::json> manifest;  // manifest.json (inswb run): the serial, each stage's exit and time
  std::optional<Csv> allan, alignment_csv, preprocessing;
  std::vector<std::filesystem::path> files;  // the result files read
};
/// The shape of a result file as the report reads it: every key it reads, of the type it reads it
/// as, with sizes a result of inswb can have. A file of another shape is exit 2 naming the file
/// and the key before anything is rendered (it was exit 5 after the figures, or minutes of
/// rendering for a noise.json of two million τ).
class Shape {
 public:
  using json = nlohmann::json;
  explicit Shape(const std::filesystem::path& file) : file_(file.string()) {}
  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    throw InputError(file_, 0, 0, "'" + key + "' " + why + " (not a result file as inswb writes it)");
  }
  enum Kind { kObject, kArray, kNumber, kNumberOrNull, kString, kStringOrNull, kBool };
  // The member `name` of the object `j` (at `at`), or nullptr when it is absent and not required.
  const json* member(const json& j, const std::string& at, const char* name, Kind kind, bool required = false) const {
    const std::string key = at.empty() ? name : at + "." + name;
    const auto it = j.find(name);
    if (it == j.end()) {
      if (required) fail(key, "is missing");
      return nullptr;
    }
    is(*it, key, kind);
    return &*it;
  }
  void is(const json& v, const std::string& key, Kind kind) const {
    static const char* kWhat[] = {"an object", "an array",         "a number",     "a number or null",
                                  "a string",  "a string or null", "true or false"};
    bool ok = false;
    switch (kind) {
      case kObject:
        ok = v.is_object();
        break;
      case kArray:
        ok = v.is_array();
        break;
      case kNumber:
        ok = v.is_number();
        break;
      case kNumberOrNull:
        ok = v.is_number() || v.is_null();
        break;
      case kString:
        ok = v.is_string();
        break;
      case kStringOrNull:
        ok = v.is_string() || v.is_null();
        break;
      case kBool:
        ok = v.is_boolean();
        break;
    }
    if (!ok) fail(key, std::string("must be ") + kWhat[kind]);
  }
  // An array of `kind` values: `exact` of them (0: any number up to `max`, at least `min`).
  const json& array(const json& j, const std::string& at, const char* name, Kind kind, std::size_t exact,
                    std::size_t max = 0, std::size_t min = 0) const {
    const json& a = *member(j, at, name, kArray, true);
    const std::string key = at.empty() ? name : at + "." + name;
    if (exact && a.size() != exact)
      fail(key, "must hold " + std::to_string(exact) + " values, not " + std::to_string(a.size()));
    if (max && a.size() > max)
      fail(key, "holds " + std::to_string(a.size()) + " values; inswb writes at most " + std::to_string(max));
    if (a.size() < min) fail(key, "must hold at least " + std::to_string(min) + " value(s)");
    for (std::size_t i = 0; i < a.size(); ++i) is(a[i], key + "[" + std::to_string(i) + "]", kind);
    return a;
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

/// The result files of `dir`, each checked for the shape the report reads (InputError naming the
/// file and the key) before anything is rendered.
Results load_results(const std::filesystem::path& dir);
/// InputError "file: 'key' reason" for a result of another shape than inswb writes.
void validate_results(const Results& r);

}  // namespace inswb::report::detail
