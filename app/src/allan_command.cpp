// `inswb allan LOG -o DIR`: noise.json, allan.csv and imu.yaml (DESIGN), a console summary and
// the spec check against the profile.
#include <array>
#include <inswb/app/allan_output.hpp>
#include <inswb/app/calibration_io.hpp>
#include <inswb/app/exit_codes.hpp>
#include <inswb/app/json_io.hpp>
#include <inswb/app/result_files.hpp>
#include <inswb/calib/characterize.hpp>
#include <inswb/devices/atomic_file.hpp>
#include <inswb/devices/calibration.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/mapped_log.hpp>
#include <memory>
#include <ostream>

#include "commands.hpp"
#include "input_options.hpp"
#include "interrupt.hpp"

namespace inswb::app::detail {
namespace {

struct AllanArgs {
  InputArgs input;
  SiteArgs site;  // for the unit check at rest only (else 45° N is assumed and said)
  std::string out_dir, axes, require;
  std::vector<std::string> calibrations;  // applied first (thermal ones at each sample's temperature)
  bool extrapolate = false;
  std::optional<std::string> statistic, grid, confidence;
  calib::AllanOptions options;  // numbers bound directly: the library's defaults are the CLI's
  bool fail_on_spec = false, progress = false;
};

const std::pair<const char*, calib::Statistic> kStats[] = {
    {"oadev", calib::Statistic::kOadev}, {"adev", calib::Statistic::kAdev}, {"mdev", calib::Statistic::kMdev},
    {"tdev", calib::Statistic::kTdev},   {"hdev", calib::Statistic::kHdev}, {"ohdev", calib::Statistic::kOhdev}};
const std::pair<const char*, calib::TauGrid> kGrids[] = {{"log", calib::TauGrid::kLog},
                                                         {"octave", calib::TauGrid::kOctave},
                                                         {"decade", calib::TauGrid::kDecade},
                                                         {"all", calib::TauGrid::kAll}};
const std::pair<const char*, calib::Term> kTerms[] = {{"quantization", calib::kQuantization},
                                                      {"white", calib::kWhite},
                                                      {"bias_instability", calib::kBiasInstability},
                                                      {"random_walk", calib::kRandomWalk},
                                                      {"rate_ramp", calib::kRateRamp}};

// --axes gx,gz: the channels to analyse.
std::array<bool, kChannelCount> channels_of(const std::string& axes) {
  std::array<bool, kChannelCount> keep{};
  if (axes.empty()) keep.fill(true);
  std::size_t start = 0;
  while (!axes.empty() && start <= axes.size()) {
    const std::size_t comma = axes.find(',', start);
    const std::string w = axes.substr(start, comma - start);
    bool found = false;
    for (int c = 0; c < kChannelCount; ++c)
      if (w == channel_name(static_cast<Channel>(c))) keep[static_cast<std::size_t>(c)] = found = true;
    if (!found) throw InputError("--axes '" + w + "' is not one of gx, gy, gz, ax, ay, az");
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return keep;
}

calib::AllanOptions options_of(const AllanArgs& a) {
  calib::AllanOptions o = a.options;
  if (a.statistic) o.statistic = pick(*a.statistic, kStats, "--statistic");
  if (a.grid) o.grid.grid = pick(*a.grid, kGrids, "--grid");
  if (a.confidence) o.confidence = confidence_option(*a.confidence);
  std::size_t start = 0;
  while (!a.require.empty() && start <= a.require.size()) {
    const std::size_t comma = a.require.find(',', start);
    o.required.push_back(pick(a.require.substr(start, comma - start), kTerms, "--require"));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  o.channels = channels_of(a.axes);
  static const std::pair<const char*, const char*> kFlags[] = {
      {"grid.per_decade", "--per-decade"}, {"threads", "--threads"}, {"fixed_alpha", "--alpha"}};
  throw_if_invalid(calib::validate(o), kFlags);
  return o;
}

int run(const AllanArgs& a, std::ostream& out, std::ostream& err) {
  const ResolvedInput in = resolve_input(a.input);
  refuse_output_inside_bag(a.out_dir, a.input.log);
  const std::optional<Geodetic> site = resolve_site(a.site);
  const calib::AllanOptions base = options_of(a);
  ProgressLine progress("allan", a.progress);
  calib::AllanOptions o = base;
  o.progress = [&](double f) { progress.update(f, ""); };
  calib::AllanResult result;
  nlohmann::json input_checks, log_description;
  std::optional<BackgroundDigest> digest;  // hashed beside the computation, not after it
  if (!is_stream_source(a.input.log)) digest.emplace(a.input.log);
  {
    // A binary log that needs no conversion is memory-mapped: no copy of its data.
    const std::unique_ptr<MappedBinaryLog> mapped = a.calibrations.empty() ? map_if_plain(a.input, in) : nullptr;
    if (mapped) {
      input_checks = check_input_units(mapped->view(), a.input.log, a.input, in, site, err);
      result = calib::characterize_noise(mapped->view(), o, a.input.log);
    } else {
      ImuLog log = read_imu_log(a.input.log, in.read);
      input_checks = check_input_units(log, a.input, in, site, err);
      log_description = log_json(log);
      if (!a.calibrations.empty()) {
        log = to_rates(std::move(log));  // a calibration corrects rates (or counts)
        apply_calibrations(log, load_calibrations(a.calibrations, a.extrapolate));
      }
      counts_to_nominal_si(log, in.profile_or_null());
      result = calib::characterize_noise(log, o);
    }
  }
  progress.finish();
  const std::vector<calib::SpecLine> spec =
      in.profile ? calib::spec_check(result, in.profile->spec) : std::vector<calib::SpecLine>{};
  nlohmann::json j = noise_json(result, spec);
  std::vector<std::filesystem::path> inputs = {a.input.log};
  if (!a.input.profile.empty()) inputs.emplace_back(a.input.profile);
  inputs.insert(inputs.end(), a.calibrations.begin(), a.calibrations.end());
  nlohmann::json options = input_options_json(a.input, a.site);
  if (!a.calibrations.empty()) options.update({{"calibration", a.calibrations}, {"extrapolate", a.extrapolate}});
  options.update({{"statistic", word_of(base.statistic, kStats)},
                  {"grid", word_of(base.grid.grid, kGrids)},
                  {"per_decade", base.grid.per_decade},
                  {"threads", base.threads},
                  {"axes", a.axes},
                  {"require", a.require},
                  {"fail_on_spec", a.fail_on_spec},
                  {"confidence", base.confidence}});  // the level used (0.68 given: the 1σ level)
  if (base.fixed_alpha) options["alpha"] = *base.fixed_alpha;
  add_site_input(inputs, a.site);
  std::map<std::filesystem::path, std::string> digests;
  if (digest) digests[digest->path()] = digest->get();
  j["provenance"] = provenance("allan", inputs, options, digests);
  if (!log_description.is_null()) j["provenance"]["log"] = log_description;
  j["input_checks"] = input_checks;
  const std::filesystem::path dir(a.out_dir);
  create_output_folder(dir);
  {  // all three files or none
    AtomicFile noise(dir / files::kNoise), csv(dir / files::kAllanCurves), yaml(dir / files::kKalibrImu);
    noise.stream() << dump_json(j) << '\n';
    // The plain files carry their provenance as comment lines (DESIGN: every result file does).
    const std::string header =
        provenance_comment_lines(j["provenance"], std::string("allan; statistic ") + word_of(base.statistic, kStats));
    csv.stream() << header << allan_csv(result);
    yaml.stream() << header << kalibr_yaml(result);
    commit_all({&noise, &csv, &yaml});
  }
  print_summary(out, result, spec);
  out << "wrote " << (dir / files::kNoise).string() << ", allan.csv, imu.yaml\n";
  const bool failed = std::any_of(spec.begin(), spec.end(),
                                  [](const calib::SpecLine& s) { return s.verdict == calib::SpecVerdict::kFail; });
  return a.fail_on_spec && failed ? kExitSpecFailed : kExitOk;
}

}  // namespace

Runner add_allan_command(CLI::App& app) {
  auto a = std::make_shared<AllanArgs>();
  CLI::App* cmd = app.add_subcommand("allan", "Allan deviation with confidence, IEEE 952 noise terms, spec check");
  add_input_options(*cmd, a->input);
  add_force_option(*cmd, a->input);
  add_site_options(*cmd, a->site);
  cmd->add_option("-o,--output", a->out_dir, "output folder (noise.json, allan.csv, imu.yaml)")->required();
  cmd->add_option(
      "--calibration", a->calibrations,
      "calibration files applied first (a thermal_calibration.json corrects each sample at its temperature)");
  cmd->add_flag("--extrapolate", a->extrapolate, "use a thermal calibration beyond its valid temperature range");
  cmd->add_flag("--fail-on-spec", a->fail_on_spec, "exit with 4 when a term is outside the profile's spec sheet");
  cmd->add_option("--confidence", a->confidence,
                  "two-sided level of every bound and of the spec check's verdicts: 0.68 (1 sigma, default), 0.90, "
                  "0.95, 0.99");
  cmd->add_option("--statistic", a->statistic, "oadev (default), adev, mdev, tdev, hdev, ohdev");
  cmd->add_option("--grid", a->grid, "log (default), octave, decade, all");
  cmd->add_option("--per-decade", a->options.grid.per_decade, "tau values per decade of the log grid")
      ->capture_default_str();
  cmd->add_option("--alpha", a->options.fixed_alpha,
                  "assume this power-law noise type for the confidence (-2..2) instead of identifying it");
  cmd->add_option("--axes", a->axes, "subset of gx,gy,gz,ax,ay,az (default: every axis present)");
  cmd->add_option("--require", a->require, "terms that must be resolved, else exit 3 with how long to record");
  cmd->add_option("--threads", a->options.threads, "worker threads")->capture_default_str();
  cmd->add_flag("--progress", a->progress, "show progress even when stderr is not a terminal");
  return [a](std::ostream& out, std::ostream& err) { return run(*a, out, err); };
}

}  // namespace inswb::app::detail
