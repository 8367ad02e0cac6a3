// What of a session run the history records (recorder.hpp), kept in the folder when the history
// cannot take it, and pushed later (push.hpp).
#include "recorder.hpp"

#include <algorithm>
#include <cstdio>
#include <inswb/app/allan_output.hpp>
#include <inswb/app/digest.hpp>
#include <inswb/app/exit_codes.hpp>
#include <inswb/app/json_io.hpp>
#include <inswb/app/result_files.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/session/push.hpp>
#include <inswb/session/run.hpp>
#include <memory>
#include <ostream>
#include <random>
#include <sstream>

#include "folder.hpp"

namespace inswb::session::detail {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char* verdict_of(const StageOutcome& o) {
  switch (o.kind) {
    case StageOutcome::Kind::kUnchanged:
      return "unchanged";
    case StageOutcome::Kind::kBlocked:
      return "blocked";
    case StageOutcome::Kind::kNotSelected:
      return "not selected";
    case StageOutcome::Kind::kRan:
      return o.code == app::kExitOk ? "ok" : o.code == app::kExitSpecFailed ? "spec failed" : "failed";
  }
  return "?";
}

std::map<std::string, std::string> outputs_of(const Manifest& m, Stage s) {
  const auto it = m.stages.find(stage_name(s));
  return it == m.stages.end() ? std::map<std::string, std::string>() : it->second.outputs;
}

// What the history holds, or will once the records waiting for it are written.
RecordedResults held(const Manifest& m, const std::string& key) {
  if (const auto w = m.unrecorded.find(key); w != m.unrecorded.end() && !w->second.empty())
    return w->second.back().results;
  const auto r = m.recorded.find(key);
  return r == m.recorded.end() ? RecordedResults() : r->second;
}

// The level of the folder's noise.json, the allan stage's recorded result.
std::optional<double> noise_level(const fs::path& dir) {
  const fs::path n = dir / app::files::kNoise;
  std::error_code ec;
  if (!fs::exists(n, ec)) return std::nullopt;
  return app::load_noise(n).confidence;
}

// The store, opened once when first needed; the reason it could not be, kept.
class LazyStore {
 public:
  explicit LazyStore(const HistoryLocation& at) : at_(at) {}
  HistoryStore* get() {
    if (!store_ && failure_.empty()) try {
        store_ = open_history(at_, HistoryAccess::kWrite);
      } catch (const InputError& e) {
        failure_ = e.reason();
      }
    return store_.get();
  }
  const std::string& failure() const { return failure_; }
  void failed(const std::string& why) {
    failure_ = why;
    store_.reset();  // a lost connection is not used again
  }

 private:
  const HistoryLocation& at_;
  std::unique_ptr<HistoryStore> store_;
  std::string failure_;
};

// The oldest record waiting for `key` has landed: the history holds its results, and the manifest
// says so at once (a failure after it leaves only the rest waiting).
void mark_first_recorded(Manifest& m, const std::string& key, const fs::path& manifest_path) {
  auto& waiting = m.unrecorded[key];
  m.recorded[key] = waiting.front().results;
  waiting.erase(waiting.begin());
  save_manifest(manifest_path, m);
}

// The records waiting for `key` written oldest first, each marked as it lands; false when the
// history could not take one (it and those after it wait on, with the new reason, said on err).
// A kept record that is not one (edited by hand) is said and left where it is: it stops the
// flush, not the record of this run.
bool flush(LazyStore& store, Manifest& m, const fs::path& manifest_path, const std::string& key,
           const std::string& shown, std::ostream& out, std::ostream& err) {
  auto& waiting = m.unrecorded[key];
  while (!waiting.empty()) {
    HistorySession kept;
    try {
      kept = record_from_json(waiting.front().record, manifest_path.string());
    } catch (const InputError& e) {
      err << "inswb: warning: " << e.what() << ": left as it is\n";
      return false;
    }
    HistoryStore* s = store.get();
    try {
      if (!s) throw HistoryUnavailable(shown, 0, 0, store.failure());
      const Recorded r = s->record(kept);
      out << "history: " << (r.added ? "recorded" : "already held") << " the record kept since " << waiting.front().at
          << " as session #" << r.id << " in " << shown << '\n';
    } catch (const InputError& e) {  // SQLite's errors are InputError; the server's HistoryUnavailable
      store.failed(e.reason());
      for (UnrecordedRecord& u : waiting) u.reason = e.reason();
      save_manifest(manifest_path, m);
      err << "inswb: warning: " << shown << ": " << e.reason() << ": " << waiting.size() << " records kept in "
          << manifest_path.string() << " still wait\n";
      return false;
    }
    mark_first_recorded(m, key, manifest_path);
  }
  m.unrecorded.erase(key);
  return true;
}

// 16 random bytes as hex: two runs that made the same record (one -o path on two machines, one
// second) still have two keys.
std::string nonce() {
  std::random_device rd;
  char b[40];
  std::snprintf(b, sizeof b, "%08x%08x%08x%08x", rd(), rd(), rd(), rd());
  return b;
}

}  // namespace

std::string as_kept(const std::string& s) {
  return json::parse(json(s).dump(-1, ' ', false, json::error_handler_t::replace)).get<std::string>();
}

std::string history_key(const HistoryLocation& at) {
  return at.key.empty() ? fs::absolute(at.file).string() : at.key;  // empty: a location made by hand (tests)
}

HistoryRecorder::HistoryRecorder(const Session& session, const fs::path& dir, const HistoryLocation& at)
    : session_(session), dir_(dir), at_(at) {}

bool HistoryRecorder::record(const std::vector<StageOutcome>& outcomes, Manifest& manifest,
                             const fs::path& manifest_path, std::ostream& out, std::ostream& err) const {
  const std::string key = history_key(at_);
  LazyStore store(at_);
  if (manifest.unrecorded.count(key)) flush(store, manifest, manifest_path, key, at_.shown, out, err);
  const RecordedResults before = held(manifest, key);
  RecordedResults now;
  std::vector<Stage> changed;
  for (const auto& o : outcomes) {
    const auto outputs = outputs_of(manifest, o.stage);
    if (outputs.empty()) continue;
    now[stage_name(o.stage)] = outputs;
    const auto was = before.find(stage_name(o.stage));
    if (was == before.end() || was->second != outputs) changed.push_back(o.stage);
  }
  if (now.empty()) {
    out << "history: nothing recorded: no stage of this session has results\n";
    return false;
  }
  if (changed.empty()) {
    out << "history: these results are already " << (manifest.unrecorded.count(key) ? "waiting to be " : "")
        << "recorded in " << at_.shown << '\n';
    return false;
  }
  HistorySession h = session_record(outcomes, manifest, changed);
  h.record_key = app::sha256_text(record_json(h).dump(-1, ' ', false, json::error_handler_t::replace) + nonce());
  // Kept before it is sent: a run killed while the history takes it (a scheduler's time limit, a
  // lock wait) leaves it waiting, and its key makes a push of a record that did land add nothing.
  manifest.unrecorded[key].push_back(
      {"the run ended before the history answered", app::now_iso(), now, record_json(h)});
  save_manifest(manifest_path, manifest);
  if (HistoryStore* s = store.get()) try {
      const Recorded r = s->record(h);
      auto& waiting = manifest.unrecorded[key];
      waiting.pop_back();
      // Older records still waiting (one that is no record) are older than this one: once they
      // land, the history holds what it holds now.
      for (UnrecordedRecord& u : waiting) u.results = now;
      if (waiting.empty()) manifest.unrecorded.erase(key);
      manifest.recorded[key] = now;
      save_manifest(manifest_path, manifest);
      out << "history: " << (r.added ? "recorded" : "already held") << " as session #" << r.id << " of "
          << session_.serial << " in " << at_.shown << '\n';
      return true;
    } catch (const InputError& e) {
      store.failed(e.reason());
    }
  manifest.unrecorded[key].back().reason = store.failure();
  save_manifest(manifest_path, manifest);
  err << "inswb: warning: " << at_.shown << ": " << store.failure()
      << ": the session is not recorded; its record is kept in " << manifest_path.string()
      << " (\"unrecorded\"): `inswb history push " << dir_.string() << " --db …` records it\n";
  out << "history: not recorded (kept in the manifest for `inswb history push`)\n";
  return false;
}

HistorySession HistoryRecorder::session_record(const std::vector<StageOutcome>& outcomes, const Manifest& manifest,
                                               const std::vector<Stage>& changed) const {
  HistorySession h;
  h.serial = session_.serial;
  h.name = session_.name;
  h.date = session_.date;
  h.operator_name = session_.operator_name;
  h.recorded_at = app::now_iso();
  h.session_file = as_kept(session_.file.string());
  h.out_dir = as_kept(dir_.string());
  h.inswb_version = app::version();
  std::vector<int> codes;
  for (const auto& o : outcomes) codes.push_back(o.code);
  h.exit_code = worst_exit_code(codes);
  for (const auto& o : outcomes) {
    HistoryStage st{stage_name(o.stage), o.code, verdict_of(o), json(outputs_of(manifest, o.stage))};
    if (o.stage == Stage::kAllan && !outputs_of(manifest, o.stage).empty()) st.confidence = noise_level(dir_);
    h.stages.push_back(std::move(st));
  }
  for (HistoryFigure& f : figures_of(dir_))
    if (const auto s = stage_from_name(f.stage); s && std::find(changed.begin(), changed.end(), *s) != changed.end())
      h.figures.push_back(std::move(f));
  return h;
}

json record_json(const HistorySession& s) {
  json stages = json::array(), figures = json::array();
  for (const HistoryStage& st : s.stages) {
    json j = {{"stage", st.stage}, {"exit_code", st.exit_code}, {"verdict", st.verdict}, {"files", st.files}};
    if (st.confidence) j["confidence"] = *st.confidence;
    stages.push_back(std::move(j));
  }
  for (const HistoryFigure& f : s.figures)
    figures.push_back({{"stage", f.stage},
                       {"name", f.name},
                       {"unit", f.unit},
                       {"value", f.value},
                       {"sigma", f.sigma},
                       {"bound_only", f.bound_only}});
  json j = {{"serial", s.serial},
            {"name", s.name},
            {"date", s.date},
            {"operator", s.operator_name},
            {"recorded_at", s.recorded_at},
            {"session_file", s.session_file},
            {"out_dir", s.out_dir},
            {"inswb_version", s.inswb_version},
            {"exit_code", s.exit_code},
            {"stages", stages},
            {"figures", figures}};
  if (!s.record_key.empty()) j["record_key"] = s.record_key;
  return j;
}

HistorySession record_from_json(const json& j, const std::string& where) {
  try {
    HistorySession s;
    s.serial = j.at("serial").get<std::string>();
    s.name = j.at("name").get<std::string>();
    s.date = j.at("date").get<std::string>();
    s.operator_name = j.at("operator").get<std::string>();
    s.recorded_at = j.at("recorded_at").get<std::string>();
    s.session_file = j.at("session_file").get<std::string>();
    s.out_dir = j.at("out_dir").get<std::string>();
    s.inswb_version = j.at("inswb_version").get<std::string>();
    s.exit_code = j.at("exit_code").get<int>();
    s.record_key = j.value("record_key", std::string());
    for (const json& st : j.at("stages")) {
      HistoryStage x{st.at("stage").get<std::string>(), st.at("exit_code").get<int>(),
                     st.at("verdict").get<std::string>(), st.at("files")};
      if (st.contains("confidence")) x.confidence = st.at("confidence").get<double>();
      s.stages.push_back(std::move(x));
    }
    for (const json& f : j.at("figures"))
      s.figures.push_back({f.at("stage").get<std::string>(), f.at("name").get<std::string>(),
                           f.at("unit").get<std::string>(), f.at("value").get<double>(), f.at("sigma").get<double>(),
                           f.at("bound_only").get<bool>()});
    return s;
  } catch (const json::exception& e) {
    throw InputError(where, 0, 0, std::string("an unrecorded history record that is not one: ") + e.what());
  }
}

}  // namespace inswb::session::detail

namespace inswb::session {

PushOutcome push_unrecorded(const std::filesystem::path& dir, const HistoryLocation& at, std::ostream& out) {
  const std::filesystem::path manifest_path = dir / app::files::kManifest;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(manifest_path, ec))
    throw InputError(manifest_path.string(), 0, 0, "no manifest here: not a folder `inswb run` wrote");
  const detail::FolderLock lock(dir);  // no run in this folder meanwhile
  std::ostringstream warnings;
  Manifest m = load_manifest(manifest_path, warnings);
  if (m.serial.empty())
    throw InputError(manifest_path.string(), 0, 0, "not a manifest inswb can read: " + warnings.str());
  const std::string key = detail::history_key(at);
  PushOutcome o;
  std::string others;
  for (const auto& [k, list] : m.unrecorded)
    if (k != key && !list.empty()) {
      others += (others.empty() ? "" : ", ") + k;
      o.elsewhere += static_cast<int>(list.size());
    }
  if (!others.empty()) out << dir.string() << ": records wait for " << others << ": give that --db\n";
  const auto waiting = m.unrecorded.find(key);
  if (waiting == m.unrecorded.end() || waiting->second.empty()) {
    out << dir.string() << ": nothing waits to be recorded in " << at.shown << '\n';
    return o;
  }
  const std::unique_ptr<HistoryStore> store = open_history(at, HistoryAccess::kWrite);
  auto& list = waiting->second;
  while (!list.empty()) {
    const Recorded r = store->record(detail::record_from_json(list.front().record, manifest_path.string()));
    (r.added ? o.added : o.already) += 1;
    out << dir.string() << ": " << (r.added ? "recorded as" : "already held as (nothing added)") << " session #" << r.id
        << " of " << m.serial << " in " << at.shown << '\n';
    detail::mark_first_recorded(m, key, manifest_path);
  }
  m.unrecorded.erase(key);
  return o;
}

int migrate_history(const HistoryLocation& at) {
  int before = 0;
  if (history_may_exist(at)) try {
      before = open_history(at, HistoryAccess::kRead)->schema_version();
    } catch (const HistoryUnavailable&) {
      throw;
    } catch (const InputError&) {
      before = 0;  // no history there yet
    }
  open_history(at, HistoryAccess::kWrite);
  return before;
}

}  // namespace inswb::session
