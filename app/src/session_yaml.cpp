// The session file (docs/sessions.md) → the command line of each stage.
#include "session_yaml.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <inswb/app/config_yaml.hpp>
#include <inswb/app/result_files.hpp>
#include <inswb/calib/confidence.hpp>
#include <inswb/devices/calibration.hpp>
#include <inswb/devices/grade.hpp>
#include <inswb/devices/log_io.hpp>
#include <map>
#include <sstream>
#include <tuple>

#include "session_parts.hpp"
#include "strict_yaml.hpp"

namespace inswb::app::detail {

namespace fs = std::filesystem;
using session::CommandLine;
using session::Session;
using session::SessionLog;
using session::SessionStage;
using session::Stage;

std::string number_word(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

fs::path resolve(const fs::path& base, const std::string& p) { return fs::absolute(base / p).lexically_normal(); }

namespace {

// A word of the session file checked by the parser the command line uses: its message, at the
// key's line and column instead of naming a flag the user never typed.
template <typename Parse>
void check_word(const StrictMap& m, const char* key, const std::string& word, Parse&& parse) {
  try {
    parse(word);
  } catch (const InputError& e) {
    m.fail(m.node(key), "'" + m.where(key) + "': " + e.reason());
  }
}

void check_one_of(const StrictMap& m, const char* key, const std::string& word,
                  std::initializer_list<const char*> valid) {
  std::string list;
  for (const char* v : valid) {
    if (word == v) return;
    list += (list.empty() ? "" : ", ") + std::string(v);
  }
  m.fail(m.node(key), "'" + m.where(key) + "' is '" + word + "', not one of: " + list);
}

}  // namespace

// A number of the session file with the range the command's own check would give it, refused here
// with the key's line and column.
std::optional<double> number_in(const StrictMap& m, const char* key, double lo, double hi, bool lo_allowed,
                                const char* unit) {
  const auto v = m.number_opt(key);
  if (!v) return v;
  if (*v < lo || (*v == lo && !lo_allowed) || *v > hi) {
    char range[96];
    std::snprintf(range, sizeof range, "%s%g..%g%s%s", lo_allowed ? "" : "above ", lo, hi, *unit ? " " : "", unit);
    m.fail(m.node(key), "'" + m.where(key) + "' must lie in " + range + " (got " + number_word(*v) + ")");
  }
  return v;
}

// The `input:` options of a log, as the CLI words every LOG takes.
void add_input_options(const StrictMap& stage, CommandLine& args) {
  const std::optional<StrictMap> in = stage.map_opt("input", {"format", "columns", "rate_hz", "gyro_unit", "accel_unit",
                                                              "time_unit", "start_s", "end_s", "topic", "temp_topic"});
  if (!in) return;
  if (const auto v = in->text_opt("format")) check_word(*in, "format", *v, parse_log_format);
  if (const auto v = in->text_opt("gyro_unit")) check_word(*in, "gyro_unit", *v, parse_gyro_unit);
  if (const auto v = in->text_opt("accel_unit")) check_word(*in, "accel_unit", *v, parse_accel_unit);
  if (const auto v = in->text_opt("time_unit")) check_word(*in, "time_unit", *v, parse_time_unit);
  number_in(*in, "rate_hz", 0.0, 1e7, false, "Hz");
  const auto start = in->number_opt("start_s"), end = in->number_opt("end_s");
  if (start && end && *end <= *start)
    in->fail(in->node("end_s"), "'" + in->where("end_s") + "' (" + number_word(*end) +
                                    " s) must be later than 'start_s' (" + number_word(*start) + " s)");
  for (const auto& [key, flag] : {std::pair<const char*, const char*>{"format", "--format"},
                                  {"columns", "--columns"},
                                  {"gyro_unit", "--gyro-unit"},
                                  {"accel_unit", "--accel-unit"},
                                  {"time_unit", "--time-unit"},
                                  {"topic", "--topic"},
                                  {"temp_topic", "--temp-topic"}})
    if (const auto v = in->text_opt(key)) args.option(flag, *v);
  for (const auto& [key, flag] :
       {std::pair<const char*, const char*>{"rate_hz", "--rate"}, {"start_s", "--start"}, {"end_s", "--end"}})
    if (const auto v = in->number_opt(key)) args.option(flag, number_word(*v));
}

// The shortest decimal that reads back as `v` (0.1, not 0.10000000000000001): a folder's name and
// the word `inswb simulate` parses.
std::string short_number(double v) {
  for (const int digits : {15, 17}) {
    char b[40];
    std::snprintf(b, sizeof b, "%.*g", digits, v);
    if (std::strtod(b, nullptr) == v || digits == 17) return b;
  }
  return number_word(v);
}

// A whole number in lo..hi, or nothing when the key is absent.
std::optional<double> whole_number_in(const StrictMap& m, const char* key, double lo, double hi) {
  const auto v = m.number_opt(key);
  if (v && (*v < lo || *v > hi || std::floor(*v) != *v))
    m.fail(m.node(key), "'" + m.where(key) + "' must be a whole number in " + short_number(lo) + ".." +
                            short_number(hi) + " (got " + number_word(*v) + ")");
  return v;
}

namespace {

// {scenario: FILE[, temperature_degC: T][, seed: N]}: simulated by `inswb simulate FILE
// --temperature-degC T --seed N` into a folder of its own, so that the plateaus of one scenario do
// not overwrite each other.
SessionLog scenario_log(const StrictMap& s, const fs::path& base, const fs::path& out_dir) {
  SessionLog l;
  l.scenario = resolve(base, s.text("scenario"));
  const Scenario sc = load_scenario(l.scenario);
  std::string folder = l.scenario.stem().string();
  // The simulator's temperature range (docs/scenarios.md "Temperature").
  if (const auto t = number_in(s, "temperature_degC", -100.0, 200.0, true, "degC")) {
    l.simulate_options.insert(l.simulate_options.end(), {"--temperature-degC", short_number(*t)});
    folder += "_T" + short_number(*t) + "degC";
  }
  if (const auto seed = whole_number_in(s, "seed", 0.0, 9007199254740992.0)) {  // 2^53: exact in a double
    l.simulate_options.insert(l.simulate_options.end(), {"--seed", short_number(*seed)});
    folder += "_seed" + short_number(*seed);
  }
  l.file = out_dir / "sim" / folder / sc.output.file;
  return l;
}

}  // namespace

SessionLog log_of(const StrictMap& m, const YAML::Node& node, const fs::path& base, const fs::path& out_dir,
                  const std::string& where) {
  if (!node.IsDefined() || node.IsNull())
    throw InputError(m.file(), 0, 0,
                     "missing key '" + where + "' (a log file, or {scenario: FILE[, temperature_degC: T, seed: N]})");
  if (node.IsScalar()) return SessionLog{resolve(base, node.as<std::string>()), {}, {}};
  return scenario_log(StrictMap(node, m.file(), where, {"scenario", "temperature_degC", "seed"}), base, out_dir);
}

bool flag_of(const StrictMap& m, const char* key) {
  const auto v = m.text_opt(key);
  if (!v) return false;
  if (*v == "true") return true;
  if (*v == "false") return false;
  m.fail(m.node(key), "'" + m.where(key) + "' must be true or false");
}

SessionStage accel_stage(const StrictMap& s, const Context& c) {
  SessionStage st{Stage::kAccel,
                  {log_of(s, s.node("log"), c.base, c.out_dir, s.where("log"))},
                  {},
                  {},
                  {files::kAccelCalibration},
                  {}};
  CommandLine& args = st.commands.emplace_back(std::vector<std::string>{"calibrate", "accel"},
                                               std::vector<std::string>{st.logs[0].file.string()});
  if (const auto plan = s.text_opt("plan")) {
    st.inputs.push_back(resolve(c.base, *plan));
    args.option("--plan", st.inputs.back().string());
  }
  if (flag_of(s, "robust")) args.flag("--robust");
  add_input_options(s, args);
  return st;
}

SessionStage gyro_stage(const StrictMap& s, const Context& c, bool with_accel) {
  SessionStage st{Stage::kGyro, {}, {}, {}, {files::kGyroCalibration}, {}};
  const YAML::Node logs = s.node("logs");
  if (!logs || !logs.IsSequence() || logs.size() == 0)
    s.fail(logs ? logs : s.node("plan"), "'" + s.where("logs") + "' must list the run logs");
  std::vector<std::string> files;
  for (std::size_t i = 0; i < logs.size(); ++i) {
    st.logs.push_back(log_of(s, logs[i], c.base, c.out_dir, s.where("logs") + "[" + std::to_string(i) + "]"));
    files.push_back(st.logs.back().file.string());
  }
  CommandLine& args = st.commands.emplace_back(std::vector<std::string>{"calibrate", "gyro"}, files);
  if (const auto plan = s.text_opt("plan")) {
    st.inputs.push_back(resolve(c.base, *plan));
    args.option("--plan", st.inputs.back().string());
  }
  if (with_accel) {
    args.option("--accel-calibration", (c.out_dir / files::kAccelCalibration).string());
    st.upstream.push_back(Stage::kAccel);
  }
  if (flag_of(s, "robust")) args.flag("--robust");
  add_input_options(s, args);
  return st;
}

namespace {

// The calibrations the session's later stages take: the ones at one temperature, and the thermal
// model instead of them for the triads it covers.
struct Calibrations {
  bool accel = false, gyro = false;
  std::vector<std::string> thermal;  // the triads thermal_calibration.json models

  bool thermal_covers(Triad t) const {
    return std::find(thermal.begin(), thermal.end(), triad_name(t)) != thermal.end();
  }
  bool any() const { return accel || gyro || !thermal.empty(); }
};

// --calibration for each calibration the session has, which the stage then depends on.
void add_calibrations(const Context& c, const Calibrations& cal, CommandLine& args, SessionStage& st) {
  for (const auto& [present, triad, stage, file] :
       {std::tuple<bool, Triad, Stage, const char*>{cal.accel, Triad::kAccel, Stage::kAccel, files::kAccelCalibration},
        {cal.gyro, Triad::kGyro, Stage::kGyro, files::kGyroCalibration}})
    if (present && !cal.thermal_covers(triad)) {
      args.option("--calibration", (c.out_dir / file).string());
      st.upstream.push_back(stage);
    }
  if (!cal.thermal.empty()) {
    args.option("--calibration", (c.out_dir / files::kThermalCalibration).string());
    st.upstream.push_back(Stage::kThermal);
  }
}

// `extrapolate: true`: the thermal model used beyond its valid range (the result records it).
void add_extrapolate(const StrictMap& s, const Calibrations& cal, CommandLine& args) {
  if (!flag_of(s, "extrapolate")) return;
  if (cal.thermal.empty())
    s.fail(s.node("extrapolate"), "'" + s.where("extrapolate") + "' extends a thermal model: the session has none");
  args.flag("--extrapolate");
}

// `confidence: 0.95`: the level of the stage's bounds and verdicts (docs/allan.md "Confidence of
// the verdict"), or the run's --confidence over it; nothing on the command line at the default,
// so that a session without the key keeps its fingerprint.
std::optional<double> allan_confidence(const StrictMap& s, std::optional<double> run_level) {
  std::optional<double> level;
  if (const auto v = s.number_opt("confidence")) {
    level = calib::confidence_level(*v);
    if (!level)
      s.fail(s.node("confidence"), "'" + s.where("confidence") + "' is " + short_number(*v) + ", not one of: " +
                                       calib::confidence_levels_text() + " (0.68 is the 1 sigma level)");
  }
  return run_level ? run_level : level;
}

// `corrected: true`: the log corrected by the session's calibrations first (`inswb apply`), then
// characterized in SI.
SessionStage allan_stage(const StrictMap& s, const Context& c, const Calibrations& cal,
                         std::optional<double> run_level) {
  const bool corrected = flag_of(s, "corrected");
  SessionStage st{Stage::kAllan,
                  {log_of(s, s.node("log"), c.base, c.out_dir, s.where("log"))},
                  {},
                  {},
                  {files::kNoise, files::kAllanCurves, files::kKalibrImu},
                  {}};
  if (corrected) {
    if (!cal.any())
      s.fail(s.node("corrected"), "'stages.allan.corrected' needs an accel, gyro or thermal stage to correct with");
    CommandLine& apply =
        st.commands.emplace_back(std::vector<std::string>{"apply"}, std::vector<std::string>{st.logs[0].file.string()});
    add_calibrations(c, cal, apply, st);
    add_extrapolate(s, cal, apply);
    add_input_options(s, apply);
    st.outputs.insert(st.outputs.begin(), files::kCorrectedLog);
    st.commands
        .emplace_back(std::vector<std::string>{"allan"},
                      std::vector<std::string>{(c.out_dir / files::kCorrectedLog).string()})
        .options({"--gyro-unit", "rad/s", "--accel-unit", "m/s^2"});
  } else {
    if (s.has("extrapolate"))
      s.fail(s.node("extrapolate"), "'stages.allan.extrapolate' applies to the corrected log: give corrected: true");
    add_input_options(s, st.commands.emplace_back(std::vector<std::string>{"allan"},
                                                  std::vector<std::string>{st.logs[0].file.string()}));
  }
  const std::optional<double> level = allan_confidence(s, run_level);
  if (level && *level != calib::kOneSigma) st.commands.back().option("--confidence", calib::confidence_word(*level));
  return st;
}

// The options of `inswb align` (docs/alignment.md), under the names of their units; each checked
// here with the range the command gives it, so that a bad one is named at its line.
// clang-format off
const std::vector<const char*> kAlignKeys = {
    "log", "reference", "grade", "input", "force_heading", "require_heading", "method", "coarse_window_s", "coarse_threshold_deg",
    "coarse_duration_s", "inertial_duration_s", "outlier_rule", "no_outliers", "cutoff_hz", "taps", "window", "fine_duration_s",
    "update_rate_hz", "zupt_sigma_mps", "extrapolate"};
// clang-format on

void add_align_options(const StrictMap& s, CommandLine& args) {
  const auto word = [&](const char* key, const char* flag, std::initializer_list<const char*> valid) {
    if (const auto v = s.text_opt(key)) {
      check_one_of(s, key, *v, valid);
      args.option(flag, *v);
    }
  };
  word("method", "--method", {"auto", "analytic", "inertial"});
  word("outlier_rule", "--outlier-rule", {"auto", "global", "local", "none"});
  word("window", "--window", {"blackman", "hamming"});
  const struct {
    const char* key;
    const char* flag;
    double lo, hi;
    bool lo_allowed;
    const char* unit;
  } kNumbers[] = {{"coarse_window_s", "--coarse-window", 0.0, 1e7, false, "s"},
                  {"coarse_threshold_deg", "--coarse-threshold", 0.0, 180.0, false, "deg"},
                  {"coarse_duration_s", "--coarse-duration", 0.0, 1e7, true, "s"},
                  {"inertial_duration_s", "--inertial-duration", 0.0, 1e7, true, "s"},
                  {"cutoff_hz", "--cutoff", 0.0, 1e6, true, "Hz"},
                  {"fine_duration_s", "--fine-duration", 0.0, 1e7, true, "s"},
                  {"update_rate_hz", "--update-rate", 0.0, 100.0, false, "Hz"},
                  {"zupt_sigma_mps", "--zupt-sigma", 0.0, 1e3, false, "m/s"}};
  for (const auto& n : kNumbers)
    if (const auto v = number_in(s, n.key, n.lo, n.hi, n.lo_allowed, n.unit)) args.option(n.flag, number_word(*v));
  if (const auto taps = s.number_opt("taps")) {
    if (*taps < 3 || *taps > 100001 || std::floor(*taps) != *taps || std::fmod(*taps, 2.0) == 0.0)
      s.fail(s.node("taps"),
             "'" + s.where("taps") + "' must be an odd whole number in 3..100001 (got " + number_word(*taps) + ")");
    args.option("--taps", number_word(*taps));
  }
  if (flag_of(s, "no_outliers")) args.flag("--no-outliers");
  if (flag_of(s, "force_heading")) args.flag("--force-heading");      // the level, with the heading flagged
  if (flag_of(s, "require_heading")) args.flag("--require-heading");  // exit 3 where only the level is determined
}

SessionStage align_stage(const StrictMap& s, const Context& c, const Calibrations& cal, bool allan) {
  SessionStage st{Stage::kAlign,
                  {log_of(s, s.node("log"), c.base, c.out_dir, s.where("log"))},
                  {},
                  {},
                  {files::kInspect, files::kAlignment, files::kAlignmentSeries, files::kPreprocessing},
                  {}};
  const std::vector<std::string> log = {st.logs[0].file.string()};
  add_input_options(
      s, st.commands.emplace_back(std::vector<std::string>{"inspect"}, log));  // inspect.json for the report's log page
  CommandLine& args = st.commands.emplace_back(std::vector<std::string>{"align"}, log);
  add_calibrations(c, cal, args, st);
  add_extrapolate(s, cal, args);
  if (allan) {
    args.option("--noise", (c.out_dir / files::kNoise).string());
    st.upstream.push_back(Stage::kAllan);
  }
  if (const auto ref = s.text_opt("reference")) {
    st.inputs.push_back(resolve(c.base, *ref));
    args.option("--reference", st.inputs.back().string());
  }
  if (const auto grade = s.text_opt("grade")) {
    if (!grade_from_name(*grade))  // the one Grade table's names
      s.fail(s.node("grade"), "'" + s.where("grade") + "' is '" + *grade + "', not one of: " + grade_names());
    args.option("--grade", *grade);
  }
  add_align_options(s, args);
  add_input_options(s, args);
  return st;
}

// A line of text of the session file (a name, an operator): UTF-8 without control characters, as
// it goes into the history, the JUnit file and the report's title page.
void check_text(const StrictMap& m, const char* key, const std::string& v) {
  if (!m.has(key)) return;
  if (const std::size_t at = invalid_utf8_at(v); at != std::string::npos)
    m.fail(m.node(key), "'" + m.where(key) + "' is not UTF-8 text (byte " + std::to_string(at + 1) + ")");
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto c = static_cast<unsigned char>(v[i]);
    if (c < 0x20 || c == 0x7F) {
      char what[64];
      std::snprintf(what, sizeof what, "a control character (0x%02X at byte %zu)", c, i + 1);
      m.fail(m.node(key), "'" + m.where(key) + "' holds " + what + ": give it as plain text");
    }
  }
}

// The serial names the unit in the history, the JUnit classnames and the folder checks: one word
// of printable UTF-8, no path pieces.
void check_serial(const StrictMap& unit, const std::string& serial) {
  check_text(unit, "serial", serial);
  const YAML::Node at = unit.node("serial");
  if (serial.empty() || serial.find_first_of("/\\ ") != std::string::npos)
    unit.fail(at, "'unit.serial' must be one word (no blanks, '/' or '\\')");
  if (serial.find("..") != std::string::npos) unit.fail(at, "'unit.serial' must not hold '..'");
  if (serial.size() > 128) unit.fail(at, "'unit.serial' is longer than 128 bytes");
}

// `date:` is a calendar date, ISO 8601 YYYY-MM-DD (the history sorts the sessions by it).
void check_date(const StrictMap& root, const std::string& d) {
  const auto digits = [&](std::size_t from, std::size_t n) {
    for (std::size_t i = from; i < from + n; ++i)
      if (i >= d.size() || d[i] < '0' || d[i] > '9') return false;
    return true;
  };
  bool ok = d.size() == 10 && digits(0, 4) && d[4] == '-' && digits(5, 2) && d[7] == '-' && digits(8, 2);
  if (ok) {
    const int y = std::stoi(d.substr(0, 4)), mo = std::stoi(d.substr(5, 2)), day = std::stoi(d.substr(8, 2));
    const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
    const int days[] = {31, leap ? 29 : 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    ok = mo >= 1 && mo <= 12 && day >= 1 && day <= days[mo - 1];
  }
  if (!ok)
    root.fail(root.node("date"), "'date' must be a calendar date YYYY-MM-DD (ISO 8601), not '" + d.substr(0, 40) + "'");
}

Session parse(const fs::path& path, const fs::path& out_dir, const SessionOverrides& overrides) {
  const YAML::Node doc = load_yaml(path);
  const StrictMap root(doc, path.string(), "",
                       {"schema_version", "description", "unit", "site", "operator", "date", "stages"});
  if (root.number("schema_version") != 1.0) root.fail(root.node("schema_version"), "schema_version must be 1");
  Session s;
  s.file = fs::absolute(path);
  Context c;
  c.base = s.file.parent_path();
  c.out_dir = fs::absolute(out_dir).lexically_normal();
  const auto unit = root.map_opt("unit", {"serial", "name", "profile"});
  if (!unit) root.fail(doc, "missing key 'unit' (serial, name, profile)");
  s.serial = unit->text("serial");
  check_serial(*unit, s.serial);
  s.name = unit->text_opt("name").value_or(s.serial);
  check_text(*unit, "name", s.name);
  if (const auto p = unit->text_opt("profile")) s.profile = resolve(c.base, *p);
  s.operator_name = root.text_opt("operator").value_or("");
  check_text(root, "operator", s.operator_name);
  s.date = root.text_opt("date").value_or("");
  if (root.has("date")) check_date(root, s.date);
  if (const auto site = root.map_opt("site", {"lat_deg", "lon_deg", "height_m", "from"})) {
    // `from`: a receiver's BESTPOS/INSPVAX/GGA file (relative to the session file); with lat_deg
    // too, both must agree within a metre (the commands check it).
    if (const auto from = site->text_opt("from")) c.site = {"--site-from", resolve(c.base, *from).string()};
    if (const auto lat = site->number_opt("lat_deg"))
      c.site.insert(c.site.end(), {"--lat", number_word(*lat)});
    else if (!site->has("from"))
      site->fail(root.node("site"), "'site' needs lat_deg or from");
    if (const auto lon = site->number_opt("lon_deg")) c.site.insert(c.site.end(), {"--lon", number_word(*lon)});
    if (const auto h = site->number_opt("height_m")) c.site.insert(c.site.end(), {"--height", number_word(*h)});
  }
  if (!s.profile.empty()) c.profile = {"--profile", s.profile.string()};
  const auto stages = root.map_opt("stages", {"accel", "gyro", "thermal", "allan", "align", "export", "report"});
  if (!stages) root.fail(doc, "missing key 'stages'");
  const auto accel = stages->map_opt("accel", {"log", "plan", "robust", "input"});
  const auto gyro = stages->map_opt("gyro", {"logs", "plan", "robust", "input"});
  const auto thermal = stages->map_opt("thermal", {"plateaus", "check", "ramp", "t_ref_degC", "max_order"});
  const auto allan = stages->map_opt("allan", {"log", "input", "corrected", "extrapolate", "confidence"});
  const std::optional<StrictMap> align =
      stages->has("align")
          ? std::optional<StrictMap>(StrictMap(stages->node("align"), path.string(), "stages.align", kAlignKeys))
          : std::nullopt;
  const auto report = stages->map_opt("report", {"enabled"});
  Calibrations cal{accel.has_value(), gyro.has_value(), {}};
  if (accel) s.stages.push_back(accel_stage(*accel, c));
  if (gyro) s.stages.push_back(gyro_stage(*gyro, c, accel.has_value()));
  if (thermal) {
    s.stages.push_back(thermal_stage(*thermal, stages->node("thermal"), c, accel.has_value()));
    cal.thermal = s.stages.back().thermal_triads;
  }
  if (allan) s.stages.push_back(allan_stage(*allan, c, cal, overrides.allan_confidence));
  if (align) s.stages.push_back(align_stage(*align, c, cal, allan.has_value()));
  if (stages->has("export")) {
    if (!allan)
      stages->fail(stages->node("export"), "'stages.export' writes the allan stage's noise model: add an allan stage");
    // The files carry the calibrations' matrices too: they wait for them and change with them.
    std::vector<Stage> upstream = {Stage::kAllan};
    if (accel) upstream.push_back(Stage::kAccel);
    if (gyro) upstream.push_back(Stage::kGyro);
    s.stages.push_back(export_stage(*stages, c, upstream));
  }
  if (s.stages.empty()) root.fail(root.node("stages"), "'stages' names no stage (accel, gyro, thermal, allan, align)");
  if (!report || flag_of(*report, "enabled") || !report->has("enabled")) {
    SessionStage r{Stage::kReport, {}, {}, {}, {files::kReport, files::kReportHtml}, {}};
    r.commands.emplace_back(std::vector<std::string>{"report"}, std::vector<std::string>{c.out_dir.string()})
        .flag("--device=" + s.name)
        .flag("--serial=" + s.serial);
    for (const SessionStage& st : s.stages) r.upstream.push_back(st.stage);
    s.stages.push_back(r);
  }
  for (SessionStage& st : s.stages) {
    if (st.stage == Stage::kReport) continue;
    for (CommandLine& args : st.commands) {
      if (args.has_output()) continue;  // built whole by its stage (the thermal stage's commands)
      if (args.command() == "apply") {  // apply takes no site, and its output is a file
        args.options(c.profile).output((c.out_dir / files::kCorrectedLog).string());
        continue;
      }
      args.options(c.site).options(c.profile).output(c.out_dir.string());
    }
    if (!s.profile.empty()) st.inputs.push_back(s.profile);
    if (c.site.size() >= 2 && c.site.front() == "--site-from") st.inputs.emplace_back(c.site[1]);
  }
  return s;
}

}  // namespace

Session load_session(const std::filesystem::path& path, const std::filesystem::path& out_dir,
                     const SessionOverrides& overrides) {
  return yaml_guard(path, [&] { return parse(path, out_dir, overrides); });
}

}  // namespace inswb::app::detail
