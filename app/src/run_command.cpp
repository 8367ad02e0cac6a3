// `inswb run SESSION.yaml -o DIR` and `inswb demo [-o DIR]` (docs/sessions.md): the whole chain of
// one unit, each stage run only when its inputs, options or upstream results changed, with a
// manifest of what ran, a JUnit file for CI and one exit code for the session.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <inswb/app/exit_codes.hpp>
#include <inswb/app/json_io.hpp>
#include <inswb/devices/atomic_file.hpp>
#include <inswb/devices/cancel.hpp>
#include <inswb/devices/error.hpp>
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
  bool only_given = false, from_given = false;  // `--only ''` is a mistake, not "no --only"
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

// Empty when `m` has the shape save_manifest() writes, else what is wrong with it: a manifest that
// is valid JSON of another shape (edited, truncated by hand, from a foreign tool) is no manifest.
std::string manifest_problem(const json& m) {
  const auto object_of = [](const json& j, const char* key, const auto& check) -> std::string {
    const auto it = j.find(key);
    if (it == j.end()) return "";
    if (!it->is_object()) return std::string("'") + key + "' is not an object";
    for (const auto& [k, v] : it->items())
      if (const std::string why = check(v); !why.empty()) return std::string("'") + key + "." + k + "' " + why;
    return "";
  };
  const auto strings = [](const json& v) -> std::string {
    if (!v.is_object()) return "is not an object";
    for (const auto& [k, x] : v.items())
      if (!x.is_string()) return "." + k + " is not a string";
    return "";
  };
  if (!m.is_object()) return "not a JSON object";
  if (!m.contains("schema_version") || !m["schema_version"].is_number_integer() || m["schema_version"] != 1)
    return "'schema_version' is not 1";
  for (const char* key : {"session", "serial", "inswb_version"})
    if (m.contains(key) && !m[key].is_string()) return std::string("'") + key + "' is not a string";
  if (!m.contains("serial")) return "no 'serial'";
  std::string why = object_of(m, "stages", [&](const json& st) -> std::string {
    if (!st.is_object()) return "is not an object";
    for (const auto& [key, want] : {std::pair<const char*, json::value_t>{"fingerprint", json::value_t::string},
                                    {"finished", json::value_t::string}})
      if (st.contains(key) && st[key].type() != want) return std::string("has a '") + key + "' that is not a string";
    if (st.contains("exit_code") && !st["exit_code"].is_number_integer())
      return "has an 'exit_code' that is not an integer";
    if (st.contains("seconds") && !st["seconds"].is_number()) return "has 'seconds' that are not a number";
    if (st.contains("outputs"))
      if (const std::string w = strings(st["outputs"]); !w.empty()) return "outputs " + w;
    return "";
  });
  if (why.empty())
    why = object_of(m, "simulations",
                    [](const json& v) -> std::string { return v.is_string() ? "" : "is not a string"; });
  if (why.empty())
    why = object_of(m, "files", [](const json& f) -> std::string {
      if (!f.is_object() || !f.contains("sha256") || !f["sha256"].is_string()) return "has no sha256 string";
      if (f.contains("size") && !f["size"].is_number()) return "has a size that is not a number";
      if (f.contains("mtime") && !f["mtime"].is_number()) return "has an mtime that is not a number";
      return "";
    });
  if (why.empty())
    why = object_of(m, "recorded", [&](const json& db) -> std::string {
      if (!db.is_object()) return "is not an object";
      for (const auto& [stage, outputs] : db.items())
        if (const std::string w = strings(outputs); !w.empty()) return "." + stage + " " + w;
      return "";
    });
  return why;
}

// The previous run's manifest, or nothing (every stage runs again) when there is none or it is not
// one this runner wrote; the second case is said.
json load_manifest(const fs::path& path, std::ostream& err) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return json::object();
  std::string why;
  try {
    json j = read_json_file(path);
    why = manifest_problem(j);
    if (why.empty()) return j;
  } catch (const InputError& e) {
    why = e.reason();
  }
  err << "inswb: warning: " << path.string() << ": not a usable manifest (" << why << "): every stage runs again\n";
  return json::object();
}

// One `inswb run` at a time on a folder: an exclusive flock on DIR/.inswb-run.lock, held until the
// run ends (the kernel lets it go when the process does, however it ends).
class FolderLock {
 public:
  explicit FolderLock(const fs::path& dir) {
    const fs::path file = dir / ".inswb-run.lock";
    fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0)
      throw InputError(file.string(), 0, 0, std::string("cannot open the folder's lock file: ") + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int e = errno;
      char pid[32] = {0};
      const ssize_t n = ::pread(fd_, pid, sizeof pid - 1, 0);
      ::close(fd_);
      std::string holder = n > 0 ? std::string(pid, static_cast<std::size_t>(n)) : std::string();
      holder.erase(std::remove_if(holder.begin(), holder.end(), [](char c) { return c < '0' || c > '9'; }),
                   holder.end());
      if (e == EWOULDBLOCK)
        throw InputError(dir.string(), 0, 0,
                         "another inswb run" + (holder.empty() ? std::string() : " (process " + holder + ")") +
                             " holds this folder (" + file.filename().string() +
                             "): one run at a time per folder; wait for it or give another -o");
      throw InputError(file.string(), 0, 0, std::string("cannot lock the folder: ") + std::strerror(e));
    }
    const std::string me = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd_, 0) == 0) (void)!::pwrite(fd_, me.data(), me.size(), 0);
  }
  ~FolderLock() { ::close(fd_); }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

// A stage of several commands (inspect then align; apply then allan) is all or nothing: the result
// files it had are kept under a second name while it runs and put back when it fails or is
// interrupted, so that no half of a stage is left beside the other half of an older run.
class StageOutputs {
 public:
  StageOutputs(const fs::path& dir, const std::vector<std::string>& outputs) {
    for (const auto& o : outputs) {
      Kept k{dir / o, dir / ("." + o + ".inswb-prev-" + std::to_string(::getpid())), false};
      std::error_code ec;
      fs::remove(k.kept, ec);
      if (fs::exists(k.file, ec)) {
        fs::create_hard_link(k.file, k.kept, ec);  // the commands replace by renaming: the old file lives on here
        if (ec) fs::copy_file(k.file, k.kept, ec);
        if (ec)
          throw InputError(k.file.string(), 0, 0,
                           "cannot keep the previous result while the stage runs: " + ec.message());
        k.had = true;
      }
      kept_.push_back(k);
    }
  }
  ~StageOutputs() {
    std::error_code ec;
    for (const Kept& k : kept_) fs::remove(k.kept, ec);
  }
  StageOutputs(const StageOutputs&) = delete;
  StageOutputs& operator=(const StageOutputs&) = delete;
  void restore() {
    std::error_code ec;
    for (const Kept& k : kept_) {
      if (k.had)
        fs::rename(k.kept, k.file, ec);
      else
        fs::remove(k.file, ec);
    }
  }

 private:
  struct Kept {
    fs::path file, kept;
    bool had;
  };
  std::vector<Kept> kept_;
};

// Two paths that name one file: the same place after resolving links, or one inode.
bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ea, eb;
  const fs::path ca = fs::weakly_canonical(a, ea), cb = fs::weakly_canonical(b, eb);
  if (!ea && !eb && ca == cb) return true;
  if (ea || eb) {
    if (fs::absolute(a).lexically_normal() == fs::absolute(b).lexically_normal()) return true;
  }
  std::error_code ec;
  return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec) && !ec;
}

struct NamedFile {
  fs::path path;
  std::string what;
};

// Every file the session reads: the session file, recorded logs, scenarios, plans, references,
// the profile and the receiver's site file.
std::vector<NamedFile> session_inputs(const Session& s) {
  std::vector<NamedFile> in = {{s.file, "the session file"}};
  for (const SessionStage& st : s.stages) {
    for (const SessionLog& l : st.logs) {
      if (l.scenario.empty())
        in.push_back({l.file, "a log of the " + st.name + " stage"});
      else
        in.push_back({l.scenario, "a scenario of the " + st.name + " stage"});
    }
    for (const auto& f : st.inputs) in.push_back({f, "an input of the " + st.name + " stage"});
  }
  return in;
}

// Every file a run writes into DIR, with what writes it.
std::vector<NamedFile> session_results(const Session& s, const fs::path& dir) {
  std::vector<NamedFile> out;
  for (const SessionStage& st : s.stages) {
    for (const auto& o : st.outputs) out.push_back({dir / o, "the " + st.name + " stage's result " + o});
    for (const SessionLog& l : st.logs)
      if (!l.scenario.empty()) {
        out.push_back({l.file, "the simulation of " + l.scenario.filename().string()});
        out.push_back({l.file.parent_path() / "truth.json", "the simulation of " + l.scenario.filename().string()});
      }
  }
  for (const char* f : {"manifest.json", "history.json", "unit_history.json", ".inswb-run.lock"})
    out.push_back({dir / f, std::string("the session's ") + f});
  return out;
}

// Before anything runs: no result of one stage may land on an input of another (an allan log kept
// in DIR as alignment.csv), and --junit must name neither an input nor a result.
void check_paths(const Session& s, const fs::path& dir, const RunArgs& a, const fs::path& db) {
  const std::vector<NamedFile> inputs = session_inputs(s), results = session_results(s, dir);
  for (const NamedFile& in : inputs)
    for (const NamedFile& r : results)
      if (same_file(in.path, r.path))
        throw InputError(in.path.string(), 0, 0,
                         in.what + " would be replaced by " + r.what +
                             ": keep inputs out of the output folder under a result's name, or give another -o");
  if (a.junit.empty()) return;
  const fs::path junit = fs::absolute(a.junit);
  std::error_code ec;
  if (fs::is_directory(junit, ec)) throw InputError(a.junit, 0, 0, "--junit names a folder: give the XML file's name");
  for (const NamedFile& f : inputs)
    if (same_file(junit, f.path))
      throw InputError(a.junit, 0, 0, "--junit would overwrite " + f.what + ": give another file name");
  for (const NamedFile& f : results)
    if (same_file(junit, f.path))
      throw InputError(a.junit, 0, 0, "--junit would overwrite " + f.what + ": give another file name");
  if (same_file(junit, dir / "report.pdf") || same_file(junit.parent_path(), dir / "figures"))
    throw InputError(a.junit, 0, 0, "--junit would land among the report's files: give another file name");
  if (!a.no_db)
    for (const char* suffix : {"", "-wal", "-shm", "-journal"})
      if (same_file(junit, db.string() + suffix))
        throw InputError(a.junit, 0, 0, "--junit would overwrite the history database: give another file name");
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
  if (now.empty()) {
    out << "history: nothing recorded: no stage of this session has results\n";
    return;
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
  write_json(
      file, unit_history_json(session.serial, open_sqlite_history(db, HistoryAccess::kRead)->sessions(session.serial)));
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
  for (HistorySession& s : open_sqlite_history(db, HistoryAccess::kRead)->sessions(session.serial))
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
      : a_(a),
        session_(std::move(session)),
        dir_(std::move(dir)),
        manifest_path_(dir_ / "manifest.json"),
        manifest_(load_manifest(manifest_path_, err)),
        hashes_(manifest_.value("files", json::object())),
        stages_(manifest_.value("stages", json::object())),
        sims_(manifest_.value("simulations", json::object())),
        out_(out),
        err_(err) {
    if (manifest_.value("serial", session_.serial) != session_.serial)
      throw InputError(manifest_path_.string(), 0, 0, "this folder holds the results of unit " + manifest_.value("serial", std::string()) + ", not " +
                                                          session_.serial + ": give another -o");
  }

  int run() {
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
    StageOutputs previous(dir_, st.outputs);
    execute(st, o);
    if (o.code != kExitOk && o.code != kExitSpecFailed) previous.restore();  // no half of a stage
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
    const std::vector<SpecRecord> spec = spec_outcomes(dir_ / "noise.json");
    const bool spec_failed = std::any_of(spec.begin(), spec.end(), [](const SpecRecord& s) { return s.verdict == "FAIL"; });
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

// --only/--from name a stage of this session: a selection that runs nothing is a mistake.
void check_selection(const RunArgs& a, const Session& s) {
  std::string present;
  for (const SessionStage& st : s.stages) present += (present.empty() ? "" : ", ") + st.name;
  for (const auto& [given, word, option] :
       {std::tuple<bool, const std::string&, const char*>{a.only_given, a.only, "--only"},
        {a.from_given, a.from, "--from"}}) {
    if (!given) continue;
    const std::string& name = word;  // a structured binding cannot be captured before C++20 (clang refuses)
    const bool in =
        std::any_of(s.stages.begin(), s.stages.end(), [&name](const SessionStage& st) { return st.name == name; });
    if (!in)
      throw InputError(
          s.file.string(), 0, 0,
          std::string(option) + " " + word + ": this session has no " + word + " stage (it has: " + present + ")");
  }
}

int run_session(const RunArgs& a, std::ostream& out, std::ostream& err) {
  if (a.only_given && a.only.empty()) throw InputError("--only needs a stage name (accel, gyro, allan, align, report)");
  if (a.from_given && a.from.empty()) throw InputError("--from needs a stage name (accel, gyro, allan, align, report)");
  check_stage_word(a.only, "--only");
  check_stage_word(a.from, "--from");
  if (!a.only.empty() && !a.from.empty()) throw InputError("give --only or --from, not both");
  const fs::path dir = fs::absolute(a.out_dir).lexically_normal();
  Session session = load_session(a.session, dir);
  check_selection(a, session);
  check_paths(session, dir, a, a.db.empty() ? default_history_path() : fs::path(a.db));
  create_output_folder(dir);
  const FolderLock lock(dir);  // before the manifest is read: the run that holds it owns the folder
  return SessionRun(a, std::move(session), dir, out, err).run();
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
  cmd->add_option("--only", a->only, "run only this stage (accel, gyro, allan, align, report)")
      ->each([a](const std::string&) { a->only_given = true; });
  cmd->add_option("--from", a->from, "run this stage and the ones after it")->each([a](const std::string&) {
    a->from_given = true;
  });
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
