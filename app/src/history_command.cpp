// `inswb history SERIAL [--db FILE|URL] [--json]` and `inswb history --all`: a unit's sessions, the
// trend of every figure with its σ, and the repeatability that follows (docs/sessions.md);
// `inswb history push DIR...` and `inswb history migrate` (docs/history.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <inswb/app/exit_codes.hpp>
#include <inswb/app/history_json.hpp>
#include <inswb/app/json_io.hpp>
#include <inswb/app/text.hpp>
#include <inswb/calib/repeatability.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/units.hpp>
#include <inswb/session/history_store.hpp>
#include <inswb/session/push.hpp>
#include <map>
#include <memory>
#include <ostream>
#include <string_view>

#include "commands.hpp"

namespace inswb::app::detail {
namespace {

struct HistoryArgs {
  std::string serial, db;
  bool json = false, all = false;
  std::vector<std::string> push_dirs;
  CLI::App *push = nullptr, *migrate = nullptr;
};

// How a figure is shown: deg/h, µg, ppm, arcsec or deg (SI inside, these at the edge); a thermal
// slope (unit "<u>/degC") in the edge unit of <u> per degC.
struct Display {
  std::string unit;
  double factor;
};
Display display_of(const HistoryFigure& f) {
  const std::string per = "/degC";
  if (f.unit.size() > per.size() && f.unit.compare(f.unit.size() - per.size(), per.size(), per) == 0) {
    HistoryFigure of_value = f;
    of_value.unit = f.unit.substr(0, f.unit.size() - per.size());
    const Display d = display_of(of_value);
    return {d.unit + per, d.factor};
  }
  if (f.unit == "rad/s") return {"deg/h", units::rad_s_to_deg_h(1.0)};
  if (f.unit == "rad/s/sqrt(Hz)") return {"deg/rt-h", units::rad_s_rthz_to_deg_rth(1.0)};
  if (f.unit == "m/s^2/sqrt(Hz)") return {"(m/s)/rt-h", units::mps2_rthz_to_mps_rth(1.0)};
  if (f.unit == "m/s^2") return {"ug", units::mps2_to_ug(1.0)};
  if (f.unit == "1") return {"ppm", 1e6};
  if (f.unit == "rad")
    return f.stage == "align" ? Display{"deg", units::kRadToDeg} : Display{"arcsec", units::rad_to_arcsec(1.0)};
  return {f.unit, 1.0};
}

}  // namespace

namespace {

// Text from the database as a terminal should show it: control characters (a NUL, an escape)
// and bytes that are not UTF-8 as \xNN.
std::string shown(const std::string& s) {
  std::string o;
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const std::size_t n = c < 0x80 ? 1 : c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : 2;
    if (c >= 0x20 && c != 0x7F && (n == 1 || invalid_utf8_at(std::string_view(s).substr(i, 4)) != 0)) {
      o += s.substr(i, n);
      i += n;
      continue;
    }
    char b[8];
    std::snprintf(b, sizeof b, "\\x%02X", c);
    o += b;
    ++i;
  }
  return o;
}

void print_unit(std::ostream& out, const std::string& serial, const std::vector<HistorySession>& sessions) {
  char b[256];
  if (sessions.empty()) return;
  out << "unit " << shown(serial) << " (" << shown(sessions.back().name) << "): " << sessions.size() << " sessions\n";
  for (const HistorySession& s : sessions) {
    std::string stages;
    for (const auto& st : s.stages)
      stages += (stages.empty() ? "" : " ") + st.stage +
                (st.confidence ? "@" + std::to_string(static_cast<int>(std::lround(*st.confidence * 100))) + "%" : "") +
                (st.exit_code == 0 ? "" : "(exit " + std::to_string(st.exit_code) + ")");
    std::snprintf(b, sizeof b, "  #%-4lld %-10s %-20s exit %d  ", s.id, shown(s.date).c_str(),
                  shown(s.recorded_at).c_str(), s.exit_code);
    out << b << shown(stages) << '\n';
  }
  const std::map<std::string, HistorySeries> series = history_series(sessions);
  int width = 28;  // the figure column: as wide as the longest name (thermal.accel.bias_x.slope_per_degC)
  for (const auto& kv : series) width = std::max(width, static_cast<int>(kv.first.size()));
  out << "  " << std::string("figure").append(static_cast<std::size_t>(width) - 6, ' ')
      << "    mean         std     repeatability [68 %]        n\n";
  for (const auto& [key, x] : series) {
    const Display d = display_of(x.first);
    const calib::Repeatability r = calib::repeatability(x.values, x.sigmas);
    char rep[96] = "bounds only";
    if (!x.bounds_only && !r.determined) std::snprintf(rep, sizeof rep, "(one session)");
    if (x.repeats && !x.bounds_only && !r.determined)
      std::snprintf(rep, sizeof rep, "(one result, %d repeats)", x.repeats);
    if (!x.bounds_only && r.determined)
      std::snprintf(rep, sizeof rep, "%.4g [%.3g, %.3g]", r.value * d.factor, r.lo * d.factor, r.hi * d.factor);
    std::snprintf(b, sizeof b, "  %-*s %11.5g %11.4g  %-26s %3zu  %s\n", width, key.c_str(), r.mean * d.factor,
                  r.std * d.factor, rep, r.n, d.unit.c_str());
    out << b;
  }
}

// Every folder is tried, whatever became of the ones before it (`push out/*`); exit 2 when one
// could not be pushed or holds records for another history.
int push(const HistoryArgs& a, std::ostream& out, std::ostream& err) {
  const session::HistoryLocation at = session::history_location(a.db);
  session::PushOutcome total;
  int failed = 0;
  for (const std::string& dir : a.push_dirs) try {
      const session::PushOutcome o = session::push_unrecorded(dir, at, out);
      total.added += o.added;
      total.already += o.already;
      total.elsewhere += o.elsewhere;
    } catch (const InputError& e) {
      err << "inswb: error: " << dir << ": " << e.what() << '\n';
      ++failed;
    }
  out << "pushed: " << total.added << " recorded, " << total.already << " already held, into " << at.shown;
  if (total.elsewhere) out << "; " << total.elsewhere << " wait for another history";
  if (failed) out << "; " << failed << " of " << a.push_dirs.size() << " folders failed";
  out << '\n';
  return failed || total.elsewhere ? kExitBadInput : kExitOk;
}

int migrate(const HistoryArgs& a, std::ostream& out) {
  const session::HistoryLocation at = session::history_location(a.db);
  const int before = session::migrate_history(at);
  if (before == session::kHistorySchemaVersion)
    out << at.shown << ": schema version " << before << ", this inswb's: nothing to do\n";
  else
    out << at.shown << ": schema version " << before << " -> " << session::kHistorySchemaVersion
        << " (one transaction)\n";
  return kExitOk;
}

int run(const HistoryArgs& a, std::ostream& out, std::ostream& err) {
  if (a.push && a.push->parsed()) return push(a, out, err);
  if (a.migrate && a.migrate->parsed()) return migrate(a, out);
  if (a.all == !a.serial.empty()) throw InputError("give a SERIAL or --all");
  const session::HistoryLocation at = session::history_location(a.db);
  if (!session::history_may_exist(at))
    throw InputError(at.shown, 0, 0, "no history here yet (inswb run records into it; --db FILE or URL)");
  const std::unique_ptr<session::HistoryStore> store =
      session::open_history(at, session::HistoryAccess::kRead);  // a read writes nothing
  if (store->schema_version() == 0)
    throw InputError(at.shown, 0, 0, "no inswb history in this database yet (inswb run records into it)");
  const std::string db = at.shown;
  if (a.all) {
    // One pass over the store, cut into units by serial (every byte of it: a serial with a NUL
    // or stored as a BLOB is a unit of its own, not a lookup that finds nothing).
    std::vector<std::vector<HistorySession>> units;
    for (HistorySession& s : store->all_sessions()) {
      if (units.empty() || units.back().front().serial != s.serial) units.emplace_back();
      units.back().push_back(std::move(s));
    }
    if (a.json) {
      dump_json(out, fleet_history_json(db, units));
      out << '\n';
      return kExitOk;
    }
    out << "fleet: " << units.size() << " units in " << db << '\n';
    for (const auto& u : units) {
      out << '\n';
      print_unit(out, u.front().serial, u);
    }
    return kExitOk;
  }
  const std::vector<HistorySession> sessions = store->sessions(a.serial);
  if (sessions.empty()) throw InputError(db, 0, 0, "no session of unit " + a.serial + " in this history");
  if (a.json) {
    write_unit_history_json(out, a.serial, sessions);
    out << '\n';
  } else
    print_unit(out, a.serial, sessions);
  return kExitOk;
}

}  // namespace

Runner add_history_command(CLI::App& app) {
  auto a = std::make_shared<HistoryArgs>();
  CLI::App* cmd = app.add_subcommand(
      "history", "a unit's sessions, the trend of every figure and its repeatability (docs/sessions.md)");
  cmd->add_option("SERIAL", a->serial, "the unit's serial number");
  cmd->add_flag("--all", a->all, "every unit of the history side by side (fleet view)");
  const char* db_help =
      "history: a SQLite file or a postgresql:// URL or libpq key=value string (default: $INSWB_HISTORY_DB, else "
      "~/.local/share/inswb/history.sqlite)";
  cmd->add_option("--db", a->db, db_help);
  cmd->add_flag("--json", a->json, "print JSON: an object with a sessions array and the parameters");
  a->push = cmd->add_subcommand("push", "record the sessions run folders kept when their history was not there");
  a->push->add_option("DIR", a->push_dirs, "run folders (inswb run -o DIR)")->required();
  a->push->add_option("--db", a->db, db_help);
  a->migrate = cmd->add_subcommand("migrate", "create or migrate the history's schema (its owner, once)");
  a->migrate->add_option("--db", a->db, db_help);
  return [a](std::ostream& out, std::ostream& err) { return run(*a, out, err); };
}

}  // namespace inswb::app::detail
