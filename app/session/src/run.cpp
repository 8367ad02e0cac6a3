// The session runner (docs/sessions.md): the rules that decide, per stage, whether it is not
// selected, blocked, unchanged or run, and what of the run the history records.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <inswb/app/digest.hpp>
#include <inswb/app/exit_codes.hpp>
#include <inswb/app/json_io.hpp>
#include <inswb/app/result_files.hpp>
#include <inswb/devices/atomic_file.hpp>
#include <inswb/devices/cancel.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/session/history_store.hpp>
#include <inswb/session/junit.hpp>
#include <inswb/session/manifest.hpp>
#include <inswb/session/run.hpp>
#include <map>
#include <ostream>
#include <sstream>

#include "fingerprint.hpp"
#include "folder.hpp"
#include "recorder.hpp"

namespace inswb::session {
namespace {

namespace fs = std::filesystem;
using app::kExitBadInput;
using app::kExitInterrupted;
using app::kExitOk;
using app::kExitSpecFailed;
using app::now_iso;
using app::sha256_file;
using app::sha256_text;
using app::unit_history_json;
using app::version;
using app::write_json;
using detail::FileHashes;

int severity(int code) {
  return code == kExitOk ? 0 : code == kExitSpecFailed ? 1 : code == kExitInterrupted ? 9 : 2 + code;
}

int worst_of(const std::vector<StageOutcome>& outcomes) {
  std::vector<int> codes;
  for (const auto& o : outcomes) codes.push_back(o.code);
  return worst_exit_code(codes);
}

bool selected(Stage stage, const RunOptions& a) {
  if (a.only) return stage == *a.only;
  return !a.from || stage >= *a.from;
}

// One session run: the stages in order, each skipped, blocked, failed or run, the manifest saved
// after every stage that ran.
class SessionRun {
 public:
  SessionRun(const Session& session, fs::path dir, const RunOptions& a, const StageRunner& runner, std::ostream& out,
             std::ostream& err)
      : a_(a),
        runner_(runner),
        session_(session),
        dir_(std::move(dir)),
        manifest_path_(dir_ / app::files::kManifest),
        manifest_(load_manifest(manifest_path_, err)),
        hashes_(manifest_.files),
        out_(out),
        err_(err) {
    if (!manifest_.serial.empty() && manifest_.serial != session_.serial)
      throw InputError(manifest_path_.string(), 0, 0,
                       "this folder holds the results of unit " + manifest_.serial + ", not " + session_.serial +
                           ": give another -o");
  }

  int run() {
    for (SessionStage& st : session_.stages)
      if (st.stage == Stage::kAlign) add_unit_history(st);
    for (std::size_t i = 0; i < session_.stages.size(); ++i) {
      throw_if_cancelled();
      SessionStage st = session_.stages[i];
      if (st.stage == Stage::kReport) {  // the history first, so that the report shows this session among the unit's
        record();
        if (selected(st.stage, a_)) write_history_for_report(st);
      }
      char head[64];
      std::snprintf(head, sizeof head, "[%zu/%zu] %s: ", i + 1, session_.stages.size(), st.name());
      const StageOutcome o = stage(st, head);
      if (o.code == kExitInterrupted) return kExitInterrupted;  // the stage said so; the manifest keeps what finished
      code_of_[st.stage] = o.code;
      outcomes_.push_back(o);
    }
    return finish();
  }

 private:
  StageOutcome stage(const SessionStage& st, const char* head) {
    StageOutcome o{st.stage, kExitOk, "", 0.0, StageOutcome::Kind::kRan};
    if (!selected(st.stage, a_)) {
      o.kind = StageOutcome::Kind::kNotSelected;
      out_ << head << "not selected\n";
      return o;
    }
    if (const auto up = failed_upstream(st)) {
      o.kind = StageOutcome::Kind::kBlocked;
      o.message = std::string("not run: the ") + stage_name(*up) + " stage failed";
      o.code = code_of_[*up];
      out_ << head << o.message << '\n';
      mark_blocked(st, stage_name(*up));
      return o;
    }
    std::string fp;
    try {
      fp = detail::fingerprint(st, hashes_, manifest_.stages);
    } catch (const InputError& e) {  // an input that is not there fails its stage, not the session
      o.code = kExitBadInput;
      o.message = std::string("inswb: error: ") + e.what() + "\n";
      err_ << o.message;
      out_ << head << "failed (exit 2)\n";
      forget(st, o);
      return o;
    }
    if (unchanged(st, fp)) {
      o.kind = StageOutcome::Kind::kUnchanged;
      const std::string& finished = manifest_.stages.at(st.name()).finished;
      o.message = "unchanged since " + (finished.empty() ? std::string("?") : finished) + ": skipped";
      out_ << head << o.message << '\n';
      if (!manifest_.stages.at(st.name()).blocked_by.empty()) {  // current again: its results are this run's
        manifest_.stages.at(st.name()).blocked_by.clear();
        save();
      }
      return o;
    }
    out_ << head << "running\n";
    detail::StageOutputs previous(dir_, st.outputs);
    execute(st, o);
    if (o.code != kExitOk && o.code != kExitSpecFailed) previous.restore();  // no half of a stage
    if (o.code == kExitInterrupted) return o;
    remember(st, fp, o);
    char tail[96];
    std::snprintf(tail, sizeof tail, "done in %.1f s (exit %d)\n", o.seconds, o.code);
    out_ << head << tail;
    save();
    return o;
  }

  bool unchanged(const SessionStage& st, const std::string& fp) const {
    const auto it = manifest_.stages.find(st.name());
    return !a_.force && it != manifest_.stages.end() && it->second.fingerprint == fp &&
           it->second.exit_code == kExitOk && detail::outputs_intact(st, it->second, dir_);
  }

  // A stage whose input is missing failed: it keeps no result in the manifest (its files are an
  // earlier run's, which the report then says), and the next run runs it again.
  void forget(const SessionStage& st, const StageOutcome& o) {
    if (!manifest_.stages.count(st.name())) return;
    remember(st, "", o);
    save();
  }

  // A blocked stage keeps its record, so that it stays current once its upstream result is back
  // as it was, but the record says the latest run did not run it.
  void mark_blocked(const SessionStage& st, const char* upstream) {
    const auto it = manifest_.stages.find(st.name());
    if (it == manifest_.stages.end()) return;
    it->second.blocked_by = upstream;
    save();
  }

  void remember(const SessionStage& st, const std::string& fp, const StageOutcome& o) {
    StageRecord r{fp, o.code, o.seconds, now_iso(), {}, {}, {}};
    for (const auto& c : st.commands) r.commands.push_back(c.argv());
    if (o.code == kExitOk)
      for (const auto& f : st.outputs) r.outputs[f] = sha256_file(dir_ / f);
    manifest_.stages[st.name()] = r;
  }

  // Scenario logs are simulated when missing or when their scenario (or its temperature, seed) changed.
  void simulate_logs(const SessionStage& st) {
    for (const auto& l : st.logs) {
      if (l.scenario.empty()) continue;
      std::string what = std::string(version()) + " " + hashes_.of(l.scenario);
      for (const auto& o : l.simulate_options) what += " " + o;
      const std::string fp = sha256_text(what);
      std::error_code ec;
      const auto known = manifest_.simulations.find(l.file.string());
      if (fs::exists(l.file, ec) && known != manifest_.simulations.end() && known->second == fp) continue;
      std::vector<std::string> argv = {"simulate", l.scenario.string()};
      argv.insert(argv.end(), l.simulate_options.begin(), l.simulate_options.end());
      argv.insert(argv.end(), {"-o", l.file.parent_path().string()});
      std::ostringstream sim_out;
      const int rc = runner_(argv, sim_out, err_);
      if (rc != kExitOk)
        throw InputError(l.scenario.string(), 0, 0,
                         "the session's scenario did not simulate (exit " + std::to_string(rc) + ")");
      out_ << "  " << sim_out.str();
      manifest_.simulations[l.file.string()] = fp;
    }
  }

  // The stage's simulations and command lines, its stderr kept for the JUnit file.
  void execute(const SessionStage& st, StageOutcome& o) {
    const auto t0 = std::chrono::steady_clock::now();
    std::ostringstream stage_err;
    try {
      simulate_logs(st);
      for (const auto& command : st.commands) {
        o.code = runner_(command.argv(), out_, stage_err);
        if (o.code != kExitOk && o.code != kExitSpecFailed) break;
      }
      if (o.code == kExitOk || o.code == kExitSpecFailed) check_thermal_models(st);
    } catch (const InputError& e) {
      stage_err << "inswb: error: " << e.what() << '\n';
      o.code = kExitBadInput;
    }
    err_ << stage_err.str();
    o.message = stage_err.str();
    o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  // allan and align take thermal_calibration.json for the triads the session file lets it cover:
  // one it does not model (ramp logs without the base's triad) would leave that triad uncorrected.
  void check_thermal_models(const SessionStage& st) const {
    if (st.thermal_triads.empty()) return;
    const fs::path file = dir_ / app::files::kThermalCalibration;
    const std::vector<std::string> models = thermal_models_of(file);
    for (const std::string& t : st.thermal_triads)
      if (std::find(models.begin(), models.end(), t) == models.end())
        throw InputError(file.string(), 0, 0,
                         "models no " + t + ", which the session's allan and align take it for: the ramp logs " +
                             "must hold the " + t + " of the ramp's base");
  }

  // The report reads whatever the folder holds (it lists what is left out), so a failed stage
  // does not block it; every other stage needs its upstream results.
  std::optional<Stage> failed_upstream(const SessionStage& st) const {
    if (st.stage == Stage::kReport) return std::nullopt;
    for (const Stage u : st.upstream) {
      const auto it = code_of_.find(u);
      if (it != code_of_.end() && it->second != kExitOk && it->second != kExitSpecFailed) return u;
    }
    return std::nullopt;
  }

  // DIR/history.json for the report's unit-history page: every session of the unit, this one too.
  void write_history_for_report(SessionStage& report) const {
    const fs::path file = dir_ / app::files::kHistory;
    std::error_code ec;
    fs::remove(file, ec);  // a stale page from another history must not appear
    if (const auto sessions = unit_sessions("the report has no unit-history page")) {
      write_json(file, unit_history_json(session_.serial, *sessions));
      report.inputs.push_back(file);
    }
  }

  // The unit's history without this folder's own sessions (so that recording this session does not
  // change what its alignment reads), for the alignment's bias prior; nothing when there is none.
  void add_unit_history(SessionStage& align) const {
    const auto sessions = unit_sessions("the alignment runs without the unit's bias prior");
    if (!sessions) return;
    std::vector<HistorySession> others;
    for (const HistorySession& s : *sessions)
      if (s.out_dir != dir_.string() && s.out_dir != detail::as_kept(dir_.string())) others.push_back(s);
    if (others.size() < 2) return;
    const fs::path file = dir_ / app::files::kUnitHistory;
    write_json(file, unit_history_json(session_.serial, others));
    align.commands.back().option("--unit-history", file.string());
    align.inputs.push_back(file);
  }

  // The unit's recorded sessions; none without a history, and none (said as a warning, with what
  // follows from it) when the history cannot be read now: a server down never fails a stage.
  // A server found unreachable is not asked again for reading in this run (each try may wait its
  // connect timeout); the record is still tried at the end.
  std::optional<std::vector<HistorySession>> unit_sessions(const char* without) const {
    if (!a_.record_history || !history_may_exist(a_.history)) return std::nullopt;
    if (!unreadable_.empty()) {
      err_ << "inswb: warning: " << a_.history.shown << ": not read (" << unreadable_ << "): " << without << '\n';
      return std::nullopt;
    }
    try {
      return open_history(a_.history, HistoryAccess::kRead)->sessions(session_.serial);
    } catch (const HistoryUnavailable& e) {
      unreadable_ = e.reason();
    } catch (const InputError& e) {
      if (a_.history.kind == HistoryLocation::Kind::kSqlite) throw;  // a file that is no history: say so
      unreadable_ = e.reason();
    }
    err_ << "inswb: warning: " << a_.history.shown << ": " << unreadable_ << ": " << without << '\n';
    return std::nullopt;
  }

  void save() {
    manifest_.session = session_.file.string();
    manifest_.serial = session_.serial;
    manifest_.date = session_.date;
    manifest_.operator_name = session_.operator_name;
    manifest_.files = hashes_.records();
    save_manifest(manifest_path_, manifest_);
  }

  void record() {
    if (!a_.record_history || recorded_) return;
    recorded_ = true;
    if (detail::HistoryRecorder(session_, dir_, a_.history).record(outcomes_, manifest_, manifest_path_, out_, err_))
      unreadable_.clear();  // it answered after all: the report's page reads it
  }

  int finish() {
    int worst = worst_of(outcomes_);
    const SpecOutcomes outcomes = spec_outcomes(dir_ / app::files::kNoise);
    const std::vector<SpecRecord>& spec = outcomes.lines;
    const bool spec_failed =
        std::any_of(spec.begin(), spec.end(), [](const SpecRecord& s) { return s.verdict == "FAIL"; });
    if (!a_.junit.empty()) write_junit(a_.junit, session_.serial, outcomes_, outcomes);
    if (a_.fail_on_spec && spec_failed && worst == kExitOk) worst = kExitSpecFailed;
    record();
    out_ << "session " << session_.serial << ": " << (worst == kExitOk ? "ok" : "exit " + std::to_string(worst))
         << (spec_failed ? " (a spec check failed)" : "") << "; results in " << dir_.string() << '\n';
    return worst;
  }

  const RunOptions& a_;
  const StageRunner& runner_;
  Session session_;
  fs::path dir_, manifest_path_;
  Manifest manifest_;
  FileHashes hashes_;
  std::vector<StageOutcome> outcomes_;
  std::map<Stage, int> code_of_;
  bool recorded_ = false;
  mutable std::string unreadable_;  // why the history could not be read in this run
  std::ostream &out_, &err_;
};

}  // namespace

int worst_exit_code(const std::vector<int>& codes) {
  int worst = kExitOk;
  for (const int c : codes) worst = severity(c) > severity(worst) ? c : worst;
  return worst;
}

void check_selection(const RunOptions& a, const Session& s) {
  if (a.only && a.from) throw InputError("give --only or --from, not both");
  std::string present;
  for (const SessionStage& st : s.stages) present += (present.empty() ? "" : ", ") + std::string(st.name());
  for (const auto& [stage, option] :
       {std::pair<std::optional<Stage>, const char*>{a.only, "--only"}, {a.from, "--from"}}) {
    if (!stage) continue;
    const Stage wanted = *stage;  // a structured binding cannot be captured before C++20 (clang refuses)
    if (std::none_of(s.stages.begin(), s.stages.end(), [wanted](const SessionStage& st) { return st.stage == wanted; }))
      throw InputError(s.file.string(), 0, 0,
                       std::string(option) + " " + stage_name(wanted) + ": this session has no " + stage_name(wanted) +
                           " stage (it has: " + present + ")");
  }
}

int run_session(const Session& session, const fs::path& dir, const RunOptions& options, const StageRunner& runner,
                std::ostream& out, std::ostream& err) {
  check_selection(options, session);
  detail::check_paths(session, dir, options.junit,
                      options.record_history && options.history.kind == HistoryLocation::Kind::kSqlite
                          ? options.history.file
                          : fs::path());
  create_output_folder(dir);
  const detail::FolderLock lock(dir);  // before the manifest is read: the run that holds it owns the folder
  return SessionRun(session, dir, options, runner, out, err).run();
}

}  // namespace inswb::session
