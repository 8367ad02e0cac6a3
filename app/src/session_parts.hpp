#pragma once
// Private: the pieces of the session file's parser that its stages share (session_yaml.cpp), for
// the thermal stage's own file (session_thermal_yaml.cpp).
#include <filesystem>
#include <inswb/session/session.hpp>
#include <optional>
#include <string>
#include <vector>

#include "strict_yaml.hpp"

namespace inswb::app::detail {

/// Where a session's relative paths start and its results go, and the words every stage takes.
struct Context {
  std::filesystem::path base, out_dir;
  std::vector<std::string> site, profile;
};

std::filesystem::path resolve(const std::filesystem::path& base, const std::string& p);
/// The shortest decimal that reads back as `v`.
std::string short_number(double v);
/// A number of the session file in the command's range, refused at its line; nothing when absent.
std::optional<double> number_in(const StrictMap& m, const char* key, double lo, double hi, bool lo_allowed,
                                const char* unit);
/// A whole number in lo..hi, or nothing when the key is absent.
std::optional<double> whole_number_in(const StrictMap& m, const char* key, double lo, double hi);
/// The `input:` options of a log, as the CLI words every LOG takes.
void add_input_options(const StrictMap& stage, session::CommandLine& args);
/// A log file, or {scenario: FILE[, temperature_degC: T, seed: N]} simulated into out_dir.
session::SessionLog log_of(const StrictMap& m, const YAML::Node& node, const std::filesystem::path& base,
                           const std::filesystem::path& out_dir, const std::string& where);
bool flag_of(const StrictMap& m, const char* key);
session::SessionStage accel_stage(const StrictMap& s, const Context& c);
session::SessionStage gyro_stage(const StrictMap& s, const Context& c, bool with_accel);

/// `stages.export` (docs/sessions.md): an `inswb export` into DIR for each entry, after the stages
/// in `upstream` (allan, and the calibrations whose matrices the files carry).
session::SessionStage export_stage(const StrictMap& stages, const Context& c,
                                   const std::vector<session::Stage>& upstream);

/// `stages.thermal` (docs/sessions.md "The thermal stage"): each plateau calibrated into
/// DIR/thermal/<name>/, then `calibrate thermal` over them into DIR.
session::SessionStage thermal_stage(const StrictMap& s, const YAML::Node& at, const Context& c, bool session_accel);

}  // namespace inswb::app::detail
