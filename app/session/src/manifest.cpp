#include <algorithm>
#include <inswb/app/json_io.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/session/manifest.hpp>
#include <nlohmann/json.hpp>
#include <ostream>

namespace inswb::session {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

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
  for (const char* key : {"session", "serial", "inswb_version", "date", "operator"})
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
  if (why.empty())
    why = object_of(m, "unrecorded", [&](const json& list) -> std::string {
      if (!list.is_array()) return "is not an array";
      for (const json& u : list) {
        if (!u.is_object() || !u.contains("reason") || !u["reason"].is_string() || !u.contains("at") ||
            !u["at"].is_string() || !u.contains("record") || !u["record"].is_object() || !u.contains("results") ||
            !u["results"].is_object())
          return "holds an entry without a reason, at, results and record";
        for (const auto& [stage, outputs] : u["results"].items())
          if (const std::string w = strings(outputs); !w.empty()) return ".results." + stage + " " + w;
      }
      return "";
    });
  return why;
}

template <typename T>
T member(const json& j, const char* key, T fallback) {
  return j.contains(key) ? j.at(key).get<T>() : fallback;
}

StageRecord stage_record(const json& j) {
  StageRecord r;
  r.fingerprint = member(j, "fingerprint", std::string());
  r.exit_code = member(j, "exit_code", -1);
  r.seconds = member(j, "seconds", 0.0);
  r.finished = member(j, "finished", std::string());
  if (j.contains("commands") && j.at("commands").is_array())
    for (const json& c : j.at("commands"))
      if (c.is_array() && std::all_of(c.begin(), c.end(), [](const json& w) { return w.is_string(); }))
        r.commands.push_back(c.get<std::vector<std::string>>());
  r.outputs = member(j, "outputs", std::map<std::string, std::string>());
  r.blocked_by = member(j, "blocked_by", std::string());
  return r;
}

FileRecord file_record(const json& j) {
  FileRecord f;
  f.size = j.contains("size") && j.at("size").is_number_unsigned() ? j.at("size").get<std::uint64_t>()
                                                                   : UINT64_MAX;  // no size: never matches a file
  // Nanoseconds since the epoch need all 64 bits: read as an integer, never through a double.
  f.mtime = j.contains("mtime") && j.at("mtime").is_number_integer() ? j.at("mtime").get<long long>() : 0;
  f.sha256 = j.at("sha256").get<std::string>();
  return f;
}

Manifest from_json(const json& j) {
  Manifest m;
  m.session = member(j, "session", std::string());
  m.serial = member(j, "serial", std::string());
  m.inswb_version = member(j, "inswb_version", std::string());
  m.date = member(j, "date", std::string());
  m.operator_name = member(j, "operator", std::string());
  const json stages = j.value("stages", json::object()),
             files = j.value("files", json::object());  // kept: items() refers to them
  for (const auto& [name, st] : stages.items()) m.stages[name] = stage_record(st);
  m.simulations = member(j, "simulations", std::map<std::string, std::string>());
  for (const auto& [path, f] : files.items()) m.files[path] = file_record(f);
  m.recorded = member(j, "recorded", std::map<std::string, RecordedResults>());
  const json unrecorded = j.value("unrecorded", json::object());  // kept: items() refers to it
  for (const auto& [db, list] : unrecorded.items())
    for (const json& u : list)
      m.unrecorded[db].push_back({u.at("reason").get<std::string>(), u.at("at").get<std::string>(),
                                  u.at("results").get<RecordedResults>(), u.at("record")});
  return m;
}

json to_json(const StageRecord& r) {
  json j = {{"fingerprint", r.fingerprint}, {"exit_code", r.exit_code}, {"seconds", r.seconds},
            {"finished", r.finished},       {"commands", r.commands},   {"outputs", r.outputs}};
  if (!r.blocked_by.empty()) j["blocked_by"] = r.blocked_by;
  return j;
}

}  // namespace

Manifest load_manifest(const fs::path& path, std::ostream& err) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return {};
  std::string why;
  try {
    const json j = app::read_json_file(path);
    why = manifest_problem(j);
    if (why.empty()) return from_json(j);
  } catch (const InputError& e) {
    why = e.reason();
  } catch (const json::exception& e) {
    why = e.what();
  }
  err << "inswb: warning: " << path.string() << ": not a usable manifest (" << why << "): every stage runs again\n";
  return {};
}

void save_manifest(const fs::path& path, const Manifest& m) {
  json stages = json::object(), files = json::object();
  for (const auto& [name, r] : m.stages) stages[name] = to_json(r);
  for (const auto& [p, f] : m.files) files[p] = {{"size", f.size}, {"mtime", f.mtime}, {"sha256", f.sha256}};
  json j = {
      {"schema_version", 1}, {"session", m.session},         {"serial", m.serial}, {"inswb_version", app::version()},
      {"stages", stages},    {"simulations", m.simulations}, {"files", files},     {"recorded", m.recorded}};
  if (!m.date.empty()) j["date"] = m.date;
  if (!m.operator_name.empty()) j["operator"] = m.operator_name;
  json unrecorded = json::object();
  for (const auto& [db, list] : m.unrecorded) {
    if (list.empty()) continue;
    for (const UnrecordedRecord& u : list)
      unrecorded[db].push_back({{"reason", u.reason}, {"at", u.at}, {"results", u.results}, {"record", u.record}});
  }
  if (!unrecorded.empty()) j["unrecorded"] = unrecorded;
  app::write_json(path, j);
}

}  // namespace inswb::session
