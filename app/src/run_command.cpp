// `inswb run SESSION.yaml -o DIR` and `inswb demo [-o DIR]` (docs/sessions.md): the whole chain of
// one unit, each stage run only when its inputs, options or upstream results changed, with a
// manifest of what ran, a JUnit file for CI and one exit code for the session.
#include <inswb/app/exit_codes.hpp>
#include <inswb/app/json_io.hpp>
#include <inswb/devices/atomic_file.hpp>
#include <inswb/devices/cancel.hpp>
#include <inswb/devices/error.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <map>
#include <memory>
#include <ostream>
#include <sstream>

#include "commands.hpp"
#include "history.hpp"
#include "junit.hpp"
#include "session.hpp"

namespace inswb::app::detail {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct RunArgs {
  std::string session, out_dir, only, from, junit, db;
  bool force = false, fail_on_spec = false, no_db = false;
};

// Content hashes of the files a stage reads; a file whose size and modification time match the
// manifest's record keeps its recorded hash (a 4 GB log is not re-read to learn it is unchanged).
class FileHashes {
 public:
  explicit FileHashes(const json& previous) {
    if (!previous.is_object()) return;
    for (const auto& [path, rec] : previous.items()) known_[path] = rec;
  }
  std::string of(const fs::path& p) {
    const std::string key = p.string();
    std::error_code ec;
    const auto size = fs::file_size(p, ec);
    if (ec) throw InputError(key, 0, 0, "cannot read: " + ec.message());
    const auto mtime = static_cast<long long>(fs::last_write_time(p, ec).time_since_epoch().count());
    const auto it = known_.find(key);
    if (it != known_.end() && it->second.value("size", -1.0) == static_cast<double>(size) && it->second.value("mtime", 0LL) == mtime)
      return it->second.at("sha256").get<std::string>();
    json rec = {{"size", size}, {"mtime", mtime}, {"sha256", sha256_file(p)}};
    known_[key] = rec;
    return rec["sha256"].get<std::string>();
  }
  json to_json() const {
    json j = json::object();
    for (const auto& [k, v] : known_) j[k] = v;
    return j;
  }

 private:
  std::map<std::string, json> known_;
};

std::string now_iso() {
  const std::time_t t = std::time(nullptr);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return b;
}

json load_manifest(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return json::object();
  try {
    json j = read_json_file(path);
    if (j.value("schema_version", 0) == 1) return j;
  } catch (const InputError&) {
  }
  return json::object();  // unreadable or foreign: every stage runs again
}

// What makes a stage's result what it is: the version, its command line, its inputs' and its
// upstream results' content.
std::string fingerprint(const SessionStage& st, FileHashes& hashes, const json& manifest_stages) {
  std::string key = std::string("inswb ") + version() + "\n";
  for (const auto& command : st.commands) {
    for (const auto& a : command) key += a + " ";
    key += "\n";
  }
  for (const auto& l : st.logs) key += "log " + (l.scenario.empty() ? hashes.of(l.file) : "scenario " + hashes.of(l.scenario)) + "\n";
  for (const auto& f : st.inputs) key += "input " + hashes.of(f) + "\n";
  for (const auto& u : st.upstream) {
    const json& up = manifest_stages.contains(u) ? manifest_stages.at(u) : json();
    key += "upstream " + u + " " + (up.is_object() ? up.value("outputs", json::object()).dump() : std::string()) + "\n";
  }
  return sha256_text(key);
}

bool outputs_intact(const SessionStage& st, const json& rec, const fs::path& dir) {
  if (!rec.contains("outputs")) return false;
  for (const auto& o : st.outputs) {
    const fs::path p = dir / o;
    std::error_code ec;
    if (!fs::exists(p, ec)) return false;
    const json& want = rec.at("outputs");
    if (!want.contains(o) || want.at(o) != sha256_file(p)) return false;
  }
  return true;
}

// Scenario logs are simulated when missing or when their scenario changed.
void simulate_logs(const SessionStage& st, FileHashes& hashes, json& sims, std::ostream& out, std::ostream& err) {
  for (const auto& l : st.logs) {
    if (l.scenario.empty()) continue;
    const std::string fp = sha256_text(std::string(version()) + " " + hashes.of(l.scenario));
    std::error_code ec;
    if (fs::exists(l.file, ec) && sims.value(l.file.string(), std::string()) == fp) continue;
    std::ostringstream sim_out;
    const int rc = run_stage({"simulate", l.scenario.string(), "-o", l.file.parent_path().string()}, sim_out, err);
    if (rc != kExitOk) throw InputError(l.scenario.string(), 0, 0, "the session's scenario did not simulate (exit " + std::to_string(rc) + ")");
    out << "  " << sim_out.str();
    sims[l.file.string()] = fp;
  }
}

int severity(int code) { return code == kExitOk ? 0 : code == kExitSpecFailed ? 1 : code == kExitInterrupted ? 9 : 2 + code; }

int worst_of(const std::vector<StageOutcome>& outcomes) {
  int worst = kExitOk;
  for (const auto& o : outcomes) worst = severity(o.code) > severity(worst) ? o.code : worst;
  return worst;
}

bool selected(const std::string& name, const RunArgs& a) {
  const auto& names = session_stage_names();
  if (!a.only.empty()) return name == a.only;
  if (a.from.empty()) return true;
  const auto pos = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) - names.begin(); };
  return pos(name) >= pos(a.from);
}

void check_stage_word(const std::string& word, const char* option) {
  const auto& names = session_stage_names();
  if (word.empty() || std::find(names.begin(), names.end(), word) != names.end()) return;
  std::string valid;
  for (const auto& n : names) valid += (valid.empty() ? "" : ", ") + n;
  throw InputError(std::string(option) + " '" + word + "' is not one of: " + valid);
}

const char* verdict_of(const StageOutcome& o) {
  switch (o.kind) {
    case StageOutcome::Kind::kUnchanged: return "unchanged";
    case StageOutcome::Kind::kBlocked: return "blocked";
    case StageOutcome::Kind::kNotSelected: return "not selected";
    case StageOutcome::Kind::kRan: return o.code == kExitOk ? "ok" : o.code == kExitSpecFailed ? "spec failed" : "failed";
  }
  return "?";
}

// One history row per session whose results differ from the last ones recorded from this folder,
// holding the figures of the stages whose results changed: an unchanged stage is not a new
// measurement of the unit, and recording it again would narrow its scatter.
void record_history(const RunArgs& a, const Session& session, const fs::path& dir, const std::vector<StageOutcome>& outcomes, const json& stages,
                    json& manifest, const fs::path& manifest_path, std::ostream& out) {
  const fs::path db = a.db.empty() ? default_history_path() : fs::path(a.db);
  const std::string db_key = fs::absolute(db).string();
  const json before = manifest.value("recorded", json::object()).value(db_key, json::object());
  json now = json::object();
  std::vector<std::string> changed;
  for (const auto& o : outcomes) {
    const json outputs = stages.value(o.stage, json::object()).value("outputs", json::object());
    if (outputs.empty()) continue;
    now[o.stage] = outputs;
    if (!before.is_object() || before.value(o.stage, json()) != outputs) changed.push_back(o.stage);
  }
  if (changed.empty()) {
    out << "history: these results are already recorded in " << db.string() << '\n';
    return;
  }
  HistorySession h;
  h.serial = session.serial;
  h.name = session.name;
  h.date = session.date;
  h.operator_name = session.operator_name;
  h.recorded_at = now_iso();
  h.session_file = session.file.string();
  h.out_dir = dir.string();
  h.inswb_version = version();
  h.exit_code = worst_of(outcomes);
  for (const auto& o : outcomes)
    h.stages.push_back({o.stage, o.code, verdict_of(o), stages.value(o.stage, json::object()).value("outputs", json::object())});
  for (HistoryFigure& f : figures_of(dir))
    if (std::find(changed.begin(), changed.end(), f.stage) != changed.end()) h.figures.push_back(std::move(f));
  const long long id = open_sqlite_history(db)->record(h);
  manifest["recorded"][db_key] = now;
  write_json(manifest_path, manifest);
  out << "history: recorded as session #" << id << " of " << session.serial << " in " << db.string() << '\n';
}

// DIR/history.json for the report's unit-history page: every session of the unit, this one too.
void write_history_for_report(const RunArgs& a, const Session& session, const fs::path& dir, SessionStage& report) {
  const fs::path file = dir / "history.json";
  std::error_code ec;
  const fs::path db = a.db.empty() ? default_history_path() : fs::path(a.db);
  if (a.no_db || !fs::exists(db, ec)) {
    fs::remove(file, ec);   // a stale page from another history must not appear
    return;
  }
  write_json(file, unit_history_json(session.serial, open_sqlite_history(db)->sessions(session.serial)));
  report.inputs.push_back(file);
}

// The unit's history without this folder's own sessions (so that recording this session does not
// change what its alignment reads), for the alignment's bias prior; nothing when there is none.
void add_unit_history(const RunArgs& a, const Session& session, const fs::path& dir, SessionStage& align) {
  if (a.no_db) return;
  const fs::path db = a.db.empty() ? default_history_path() : fs::path(a.db);
  std::error_code ec;
  if (!fs::exists(db, ec)) return;
  std::vector<HistorySession> others;
  for (HistorySession& s : open_sqlite_history(db)->sessions(session.serial))
    if (fs::path(s.out_dir) != dir) others.push_back(std::move(s));
  if (others.size() < 2) return;
  const fs::path file = dir / "unit_history.json";
  write_json(file, unit_history_json(session.serial, others));
  align.commands.back().insert(align.commands.back().end() - 2, {"--unit-history", file.string()});   // before -o DIR
  align.inputs.push_back(file);
}

// One session run: the stages in order, each skipped, blocked, failed or run, the manifest saved
// after every stage that ran.
class SessionRun {
 public:
  SessionRun(const RunArgs& a, Session session, fs::path dir, std::ostream& out, std::ostream& err)
      : a_(a), session_(std::move(session)), dir_(std::move(dir)), manifest_path_(dir_ / "manifest.json"), manifest_(load_manifest(manifest_path_)),
        hashes_(manifest_.value("files", json::object())), stages_(manifest_.value("stages", json::object())),
        sims_(manifest_.value("simulations", json::object())), out_(out), err_(err) {
    if (manifest_.value("serial", session_.serial) != session_.serial)
      throw InputError(manifest_path_.string(), 0, 0, "this folder holds the results of unit " + manifest_.value("serial", std::string()) + ", not " +
                                                          session_.serial + ": give another -o");
  }

  int run() {
    create_output_folder(dir_);
    for (SessionStage& st : session_.stages)
      if (st.name == "align") add_unit_history(a_, session_, dir_, st);
    for (std::size_t i = 0; i < session_.stages.size(); ++i) {
      throw_if_cancelled();
      SessionStage st = session_.stages[i];
      if (st.name == "report") {   // the history first, so that the report shows this session among the unit's
        record();
        write_history_for_report(a_, session_, dir_, st);
      }
      char head[64];
      std::snprintf(head, sizeof head, "[%zu/%zu] %s: ", i + 1, session_.stages.size(), st.name.c_str());
      const StageOutcome o = stage(st, head);
      if (o.code == kExitInterrupted) return kExitInterrupted;   // the stage said so; the manifest keeps what finished
      code_of_[st.name] = o.code;
      outcomes_.push_back(o);
    }
    return finish();
  }

 private:
  StageOutcome stage(const SessionStage& st, const char* head) {
    StageOutcome o{st.name, kExitOk, "", 0.0, StageOutcome::Kind::kRan};
    if (!selected(st.name, a_)) {
      o.kind = StageOutcome::Kind::kNotSelected;
      out_ << head << "not selected\n";
      return o;
    }
    if (const std::string up = failed_upstream(st); !up.empty()) {
      o.kind = StageOutcome::Kind::kBlocked;
      o.message = "not run: the " + up + " stage failed";
      o.code = code_of_[up];
      out_ << head << o.message << '\n';
      return o;
    }
    std::string fp;
    try {
      fp = fingerprint(st, hashes_, stages_);
    } catch (const InputError& e) {   // an input that is not there fails its stage, not the session
      o.code = kExitBadInput;
      o.message = std::string("inswb: error: ") + e.what() + "\n";
      err_ << o.message;
      out_ << head << "failed (exit 2)\n";
      return o;
    }
    const json rec = stages_.value(st.name, json::object());
    if (!a_.force && rec.value("fingerprint", std::string()) == fp && rec.value("exit_code", -1) == kExitOk && outputs_intact(st, rec, dir_)) {
      o.kind = StageOutcome::Kind::kUnchanged;
      o.message = "unchanged since " + rec.value("finished", std::string("?")) + ": skipped";
      out_ << head << o.message << '\n';
      return o;
    }
    out_ << head << "running\n";
    execute(st, o);
    if (o.code == kExitInterrupted) return o;
    json outputs = json::object();
    if (o.code == kExitOk)
      for (const auto& f : st.outputs) outputs[f] = sha256_file(dir_ / f);
    stages_[st.name] = {{"fingerprint", fp}, {"exit_code", o.code}, {"seconds", o.seconds}, {"finished", now_iso()}, {"commands", st.commands},
                        {"outputs", outputs}};
    char tail[96];
    std::snprintf(tail, sizeof tail, "done in %.1f s (exit %d)\n", o.seconds, o.code);
    out_ << head << tail;
    save_manifest();
    return o;
  }

  // The stage's simulations and command lines, its stderr kept for the JUnit file.
  void execute(const SessionStage& st, StageOutcome& o) {
    const auto t0 = std::chrono::steady_clock::now();
    std::ostringstream stage_err;
    try {
      simulate_logs(st, hashes_, sims_, out_, err_);
      for (const auto& command : st.commands) {
        o.code = run_stage(command, out_, stage_err);
        if (o.code != kExitOk && o.code != kExitSpecFailed) break;
      }
    } catch (const InputError& e) {
      stage_err << "inswb: error: " << e.what() << '\n';
      o.code = kExitBadInput;
    }
    err_ << stage_err.str();
    o.message = stage_err.str();
    o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  // The report reads whatever the folder holds (it lists what is left out), so a failed stage
  // does not block it; every other stage needs its upstream results.
  std::string failed_upstream(const SessionStage& st) const {
    if (st.name == "report") return "";
    for (const auto& u : st.upstream) {
      const auto it = code_of_.find(u);
      if (it != code_of_.end() && it->second != kExitOk && it->second != kExitSpecFailed) return u;
    }
    return "";
  }

  void save_manifest() {
    manifest_ = {{"schema_version", 1}, {"session", session_.file.string()}, {"serial", session_.serial}, {"inswb_version", version()},
                 {"stages", stages_}, {"simulations", sims_}, {"files", hashes_.to_json()}, {"recorded", manifest_.value("recorded", json::object())}};
    write_json(manifest_path_, manifest_);
  }

  void record() {
    if (a_.no_db || recorded_) return;
    recorded_ = true;
    record_history(a_, session_, dir_, outcomes_, stages_, manifest_, manifest_path_, out_);
  }

  int finish() {
    int worst = worst_of(outcomes_);
    const std::vector<SpecOutcome> spec = spec_outcomes(dir_ / "noise.json");
    const bool spec_failed = std::any_of(spec.begin(), spec.end(), [](const SpecOutcome& s) { return s.verdict == "FAIL"; });
    if (!a_.junit.empty()) write_junit(a_.junit, session_.serial, outcomes_, spec);
    if (a_.fail_on_spec && spec_failed && worst == kExitOk) worst = kExitSpecFailed;
    record();
    out_ << "session " << session_.serial << ": " << (worst == kExitOk ? "ok" : "exit " + std::to_string(worst))
         << (spec_failed ? " (a spec check failed)" : "") << "; results in " << dir_.string() << '\n';
    return worst;
  }

  const RunArgs& a_;
  Session session_;
  fs::path dir_, manifest_path_;
  json manifest_;
  FileHashes hashes_;
  json stages_, sims_;
  std::vector<StageOutcome> outcomes_;
  std::map<std::string, int> code_of_;
  bool recorded_ = false;
  std::ostream &out_, &err_;
};

int run_session(const RunArgs& a, std::ostream& out, std::ostream& err) {
  check_stage_word(a.only, "--only");
  check_stage_word(a.from, "--from");
  if (!a.only.empty() && !a.from.empty()) throw InputError("give --only or --from, not both");
  const fs::path dir = fs::absolute(a.out_dir).lexically_normal();
  return SessionRun(a, load_session(a.session, dir), dir, out, err).run();
}

// The options `run` and `demo` share.
void add_session_options(CLI::App& cmd, RunArgs& a) {
  cmd.add_flag("--force", a.force, "re-run the selected stages even when nothing changed");
  cmd.add_option("--junit", a.junit, "write the stages' verdicts and the spec checks as JUnit XML");
  cmd.add_option("--db", a.db, "history database (default: $INSWB_HISTORY_DB, else ~/.local/share/inswb/history.sqlite)");
  cmd.add_flag("--no-db", a.no_db, "do not record the session in the history");
}

}  // namespace

Runner add_run_command(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "a lab session: every stage of one unit from a session file, incremental (docs/sessions.md)");
  cmd->add_option("SESSION", a->session, "session YAML (docs/sessions.md)")->required();
  cmd->add_option("-o,--output", a->out_dir, "output folder: results, manifest.json, report.pdf")->required();
  add_session_options(*cmd, *a);
  cmd->add_option("--only", a->only, "run only this stage (accel, gyro, allan, align, report)");
  cmd->add_option("--from", a->from, "run this stage and the ones after it");
  cmd->add_flag("--fail-on-spec", a->fail_on_spec, "exit with 4 when a spec check fails");
  return [a](std::ostream& out, std::ostream& err) { return run_session(*a, out, err); };
}

Runner add_demo_command(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  a->session = (fs::path(INSWB_SOURCE_DIR) / "datasets/demo/session.yaml").string();
  a->out_dir = "out/demo";
  CLI::App* cmd = app.add_subcommand("demo", "the bundled demo session: simulate one IMU500, run the three stages and the report");
  cmd->add_option("-o,--output", a->out_dir, "output folder (default out/demo)");
  cmd->add_option("--session", a->session, "the demo's session file (default: datasets/demo/session.yaml of the source tree)");
  add_session_options(*cmd, *a);
  return [a](std::ostream& out, std::ostream& err) { return run_session(*a, out, err); };
}

}  // namespace inswb::app::detail
