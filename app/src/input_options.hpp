#pragma once
// Private: the input options every LOG takes (DESIGN "Command line and files"), bound to the
// library's InputOptions and SiteCoordinates; devices (input_resolution.hpp) resolves them.
#include <CLI/CLI.hpp>
#include <cstddef>
#include <inswb/devices/device_profile.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/input_resolution.hpp>
#include <inswb/devices/log_io.hpp>
#include <inswb/devices/mapped_log.hpp>
#include <inswb/devices/options.hpp>
#include <inswb/devices/site.hpp>
#include <inswb/devices/site_source.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>

namespace inswb::app::detail {

struct InputArgs {
  std::string log;
  InputOptions options;  // bound directly: the library resolves them (resolve_read_options)
  std::string profile;
  bool force = false;  // compute even when the unit checks fail (the result records it)
};

struct SiteArgs {
  SiteCoordinates coordinates;  // --lat/--lon/--height, bound directly
  std::string site_from;        // a receiver's file: BESTPOS/INSPVAX records or NMEA GGA
  /// The fix read from `site_from` by resolve_site, kept for the provenance (read once).
  mutable std::shared_ptr<const SiteFix> fix;
};

/// `with_log` false: the caller adds its own LOG positional (several logs).
void add_input_options(CLI::App& cmd, InputArgs& args, bool with_log = true);
void add_site_options(CLI::App& cmd, SiteArgs& args);
/// `--force` of the commands that compute (not `inspect`).
void add_force_option(CLI::App& cmd, InputArgs& args);

struct ResolvedInput {
  ReadOptions read;
  std::optional<DeviceProfile> profile;
  const DeviceProfile* profile_or_null() const { return profile ? &*profile : nullptr; }
};
/// The --profile loaded and the read options resolved with it (resolve_read_options).
ResolvedInput resolve_input(const InputArgs& args);
/// The site of --site-from (reconciled with --lat/--lon/--height when both are given:
/// reconcile_site) or of --lat/--lon/--height; nullopt when neither is given.
std::optional<Geodetic> resolve_site(const SiteArgs& args);
/// The unit checks of `inspect` (time unit, |f| and |omega| at rest) on a log about to be computed
/// on. A failure is an InputError naming the mix-up and its fix, unless --force was given: then
/// each failure is printed to `err` as a warning. A warning of the time check (a declared time
/// unit outside 5 Hz-50 kHz) is printed to `err` and kept. Returns {"status": "passed"|"overridden",
/// "findings": [{"check", "verdict", "message"}...]} for the result file.
nlohmann::json check_input_units(const ImuLog& log, const InputArgs& args, const ResolvedInput& in,
                                 const std::optional<Geodetic>& site, std::ostream& err);
/// The same on a memory-mapped log, read where it lies (`source` names it in the error).
nlohmann::json check_input_units(const LogView& view, const std::string& source, const InputArgs& args,
                                 const ResolvedInput& in, const std::optional<Geodetic>& site, std::ostream& err);
/// The binary log `args` names, memory-mapped, when it can be used as it lies: a file (not a
/// stream) in the binary format, with no axis remapping, slicing, topic or counts to convert.
/// Otherwise nullptr (read it with read_imu_log).
std::unique_ptr<MappedBinaryLog> map_if_plain(const InputArgs& args, const ResolvedInput& in);
/// InputError when `output` names the same file as any of `inputs` (an output never replaces an input).
void refuse_output_onto_input(const std::filesystem::path& output, const std::vector<std::filesystem::path>& inputs);
/// InputError when the output folder lies inside `log` and `log` is a folder (a rosbag2 bag): the
/// results would change the bag they came from. Nothing for an empty `output`.
void refuse_output_inside_bag(const std::filesystem::path& output, const std::filesystem::path& log);
/// The value `word` names in `table`; InputError "OPTION 'word' is not one of: ..." otherwise.
template <typename E, std::size_t N>
E pick(const std::string& word, const std::pair<const char*, E> (&table)[N], const char* option) {
  std::string valid;
  for (const auto& [w, e] : table) {
    if (word == w) return e;
    valid += (valid.empty() ? "" : ", ") + std::string(w);
  }
  throw InputError(std::string(option) + " '" + word + "' is not one of: " + valid);
}
/// The word of `value` in `table` (the reverse of pick).
template <typename E, std::size_t N>
const char* word_of(const E& value, const std::pair<const char*, E> (&table)[N]) {
  for (const auto& [w, e] : table)
    if (e == value) return w;
  return "?";
}
/// InputError "FLAG reason" for an Options::validate() problem, the field named by its flag in
/// `flags` (library field, CLI flag).
template <std::size_t N>
void throw_if_invalid(const Validation& problem, const std::pair<const char*, const char*> (&flags)[N]) {
  if (!problem) return;
  for (const auto& [field, flag] : flags)
    if (problem->option == field) throw InputError(std::string(flag) + " " + problem->reason);
  throw InputError(problem->option + " " + problem->reason);
}
/// The site from --lat/--lon/--height, else the one the log carries; InputError `why` otherwise.
Geodetic require_site(const SiteArgs& site, const ImuLog& log, const std::string& why);
/// The options as given, for provenance (with the fix --site-from gave).
nlohmann::json input_options_json(const InputArgs& args, const SiteArgs& site);
/// What the log itself says of its time and device, for provenance: the time base, the first and
/// last sample in GPS week and seconds (GPS time), the device and its flagged samples.
nlohmann::json log_json(const ImuLog& log);
/// --site-from's file joins the hashed inputs of the provenance.
void add_site_input(std::vector<std::filesystem::path>& inputs, const SiteArgs& site);

}  // namespace inswb::app::detail
