#pragma once
// Private: the input options every LOG takes (DESIGN "Command line and files"), as CLI11 strings,
// turned into typed ReadOptions once.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include <inswb/devices/device_profile.hpp>
#include <inswb/devices/log_io.hpp>
#include <inswb/devices/site.hpp>

namespace inswb::app::detail {

struct InputArgs {
  std::string log;
  std::string format, columns, gyro_unit, accel_unit, profile;
  std::optional<double> rate_hz, start_s, end_s;
  bool force = false;   // compute even when the unit checks fail (the result records it)
};

struct SiteArgs {
  std::optional<double> lat_deg, lon_deg, height_m;
};

/// `with_log` false: the caller adds its own LOG positional (several logs).
void add_input_options(CLI::App& cmd, InputArgs& args, bool with_log = true);
void add_site_options(CLI::App& cmd, SiteArgs& args);
/// `--force` of the commands that compute (not `inspect`).
void add_force_option(CLI::App& cmd, InputArgs& args);

struct ResolvedInput {
  ReadOptions read;
  std::optional<DeviceProfile> profile;
};
/// Parses the words; a profile's counts output makes counts the default unit.
ResolvedInput resolve_input(const InputArgs& args);
std::optional<Geodetic> resolve_site(const SiteArgs& args);
/// Raw counts become nominal SI rates through the profile's offset and sensitivity; InputError
/// when a triad is in counts and there is no profile.
void counts_to_nominal_si(ImuLog& log, const std::optional<DeviceProfile>& profile);
/// The unit checks of `inspect` (time unit, |f| and |omega| at rest) on a log about to be computed
/// on. A failure is an InputError naming the mix-up and its fix, unless --force was given: then
/// each failure is printed to `err` as a warning. Returns {"status": "passed"|"overridden",
/// "findings": [...]} for the result file.
nlohmann::json check_input_units(const ImuLog& log, const InputArgs& args, const ResolvedInput& in,
                                 const std::optional<Geodetic>& site, std::ostream& err);
/// InputError naming `option` unless `value` is finite and lies in (lo, hi] (or [lo, hi] with
/// `lo_inclusive`); absent values pass.
void require_range(const char* option, const std::optional<double>& value, double lo, double hi, bool lo_inclusive = false);
/// InputError when `output` names the same file as any of `inputs` (an output never replaces an input).
void refuse_output_onto_input(const std::filesystem::path& output, const std::vector<std::filesystem::path>& inputs);
/// The options as given, for provenance.
nlohmann::json input_options_json(const InputArgs& args, const SiteArgs& site);

}  // namespace inswb::app::detail
