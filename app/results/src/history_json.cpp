// The unit-history document: written by `inswb history --json` and `inswb run`, read back by
// `inswb align --unit-history`.
#include <cmath>
#include <inswb/app/history_json.hpp>
#include <inswb/app/json_io.hpp>
#include <inswb/calib/repeatability.hpp>
#include <inswb/devices/error.hpp>
#include <ostream>
#include <set>

namespace inswb::app {
namespace {

using nlohmann::json;

// One session of the unit-history JSON. Built in place and moved, never through initializer
// lists of the big parts (each of those is a deep copy: with 20 000 sessions they were most of the time).
json session_json(const HistorySession& s) {
  json stages = json::array();
  for (const auto& st : s.stages) {
    json& e = stages.emplace_back(json::object());
    e["stage"] = st.stage;
    e["exit_code"] = st.exit_code;
    e["verdict"] = st.verdict;
    e["files"] = st.files;
    if (st.confidence) e["confidence"] = *st.confidence;  // the allan stage's level
  }
  json figures = json::object();
  for (const auto& f : s.figures) {
    json& e = figures[f.stage + "." + f.name];
    e["value"] = f.value;
    e["sigma"] = f.sigma;
    e["unit"] = f.unit;
    e["bound_only"] = f.bound_only;
  }
  json e = json::object();
  e["id"] = s.id;
  e["date"] = s.date;
  e["recorded_at"] = s.recorded_at;
  e["operator"] = s.operator_name;
  e["session_file"] = s.session_file;
  e["out_dir"] = s.out_dir;
  e["inswb_version"] = s.inswb_version;
  e["exit_code"] = s.exit_code;
  e["stages"] = std::move(stages);
  e["figures"] = std::move(figures);
  return e;
}

json parameters_json(const std::vector<HistorySession>& sessions) {
  json params = json::object();
  for (auto& [key, x] : history_series(sessions)) {
    const calib::Repeatability r = calib::repeatability(x.values, x.sigmas);
    const bool shown = r.determined && !x.bounds_only;
    json& p = params[key];
    p["unit"] = x.first.unit;
    p["n"] = r.n;
    p["values"] = std::move(x.values);
    p["sigmas"] = std::move(x.sigmas);
    p["dates"] = std::move(x.dates);
    p["mean"] = r.mean;
    p["std"] = r.std;
    p["bounds_only"] = x.bounds_only;
    p["repeatability"] = shown ? json(r.value) : json(nullptr);
    p["repeatability_lo"] = shown ? json(r.lo) : json(nullptr);
    p["repeatability_hi"] = shown ? json(r.hi) : json(nullptr);
    std::string note = x.bounds_only ? "upper bounds only: the logs did not resolve this term" : r.note;
    if (x.repeats)
      note += (note.empty() ? "" : "; ") + std::to_string(x.repeats) +
              " sessions repeat an earlier session's result to the last bit (one log processed again): counted once";
    p["note"] = note;
    p["repeated"] = x.repeats;
  }
  return params;
}

// The document without its sessions: its keys in nlohmann's (sorted) order, "sessions" last.
json unit_envelope(const std::string& serial, const std::vector<HistorySession>& sessions) {
  json out = json::object();
  out["schema_version"] = 1;
  out["serial"] = serial;
  out["name"] = sessions.empty() ? "" : sessions.back().name;
  out["parameters"] = parameters_json(sessions);
  return out;
}

}  // namespace

std::map<std::string, HistorySeries> history_series(const std::vector<HistorySession>& sessions) {
  std::map<std::string, HistorySeries> out;
  std::map<std::string, std::set<std::pair<double, double>>> seen;
  for (const HistorySession& s : sessions)
    for (const HistoryFigure& f : s.figures) {
      const std::string key = f.stage + "." + f.name;
      HistorySeries& x = out[key];
      if (f.sigma > 0 && !seen[key].insert({f.value, f.sigma}).second) {
        ++x.repeats;
        continue;
      }
      if (x.values.empty()) x.first = f;
      x.values.push_back(f.value);
      x.sigmas.push_back(f.sigma);
      x.dates.push_back(s.date.empty() ? s.recorded_at : s.date);
      x.bounds_only = x.bounds_only || f.bound_only;
    }
  return out;
}

json unit_history_json(const std::string& serial, const std::vector<HistorySession>& sessions) {
  json out = unit_envelope(serial, sessions);
  json list = json::array();
  list.get_ref<json::array_t&>().reserve(sessions.size());
  for (const HistorySession& s : sessions) list.push_back(session_json(s));
  out["sessions"] = std::move(list);
  return out;
}

json fleet_history_json(const std::string& db, const std::vector<std::vector<HistorySession>>& units) {
  json list = json::array();
  for (const auto& u : units) list.push_back(unit_history_json(u.front().serial, u));
  json all = json::object();
  all["schema_version"] = 1;
  all["db"] = db;
  all["units"] = std::move(list);
  return all;
}

void write_unit_history_json(std::ostream& out, const std::string& serial,
                             const std::vector<HistorySession>& sessions) {
  // The bytes of dump_json(unit_history_json(...)), one session's tree at a time: the whole tree
  // of 20 000 sessions is a gigabyte of small allocations. nlohmann prints an object's members
  // in key order, "sessions" last, each array element on its own lines two spaces in.
  json envelope = unit_envelope(serial, sessions);
  envelope["sessions"] = json::array();
  std::string head = dump_json(envelope);
  const std::string empty_tail = "[]\n}";
  if (sessions.empty() || head.size() < empty_tail.size() ||
      head.compare(head.size() - empty_tail.size(), empty_tail.size(), empty_tail) != 0) {
    out << dump_json(unit_history_json(serial, sessions));
    return;
  }
  head.erase(head.size() - empty_tail.size());
  out << head << "[\n";
  for (std::size_t i = 0; i < sessions.size(); ++i) {
    out << "    ";
    dump_json(out, session_json(sessions[i]), 4);
    out << (i + 1 < sessions.size() ? ",\n" : "\n");
  }
  out << "  ]\n}";
}

align::UnitRepeatability load_unit_history(const std::string& path) {
  const nlohmann::json j = read_json_file(path);
  try {
    if (j.at("schema_version").get<int>() != 1) throw InputError(path, 0, 0, "schema_version must be 1");
    const nlohmann::json& p = j.at("parameters");
    align::UnitRepeatability u;
    for (const Triad t : {Triad::kGyro, Triad::kAccel}) {
      double r2 = 0.0, hi2 = 0.0;
      std::size_t n = 0;
      bool all = true;
      for (const char* axis : {"x", "y", "z"}) {
        const std::string key = std::string(t == Triad::kGyro ? "gyro" : "accel") + ".bias_" + axis;
        if (!p.contains(key) || !p.at(key).at("repeatability_hi").is_number()) {
          all = false;
          break;
        }
        r2 += std::pow(p.at(key).at("repeatability").get<double>(), 2) / 3.0;
        hi2 += std::pow(p.at(key).at("repeatability_hi").get<double>(), 2) / 3.0;
        n = p.at(key).at("n").get<std::size_t>();
      }
      if (!all) continue;
      (t == Triad::kGyro ? u.gyro_bias : u.accel_bias) = std::sqrt(r2);
      (t == Triad::kGyro ? u.gyro_bias_hi : u.accel_bias_hi) = std::sqrt(hi2);
      (t == Triad::kGyro ? u.gyro_sessions : u.accel_sessions) = n;
    }
    return u;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, 0, 0, std::string("not the output of inswb history --json: ") + e.what());
  }
}

}  // namespace inswb::app
