#pragma once
// The units' history as documents (docs/sessions.md "History"): one session's stages and key
// figures, and `inswb history SERIAL --json`, which `inswb align --unit-history` reads back.
#include <inswb/align/model.hpp>
#include <iosfwd>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace inswb::app {

/// One figure of one stage: e.g. stage "gyro", name "bias_x", SI value and 1σ (0: not known).
struct HistoryFigure {
  std::string stage, name, unit;
  double value = 0.0, sigma = 0.0;
  bool bound_only = false;  // an upper bound (a noise term the log could not resolve), not a measurement
};

struct HistoryStage {
  std::string stage;
  int exit_code = 0;
  std::string verdict;   // ok, failed, unchanged, ...
  nlohmann::json files;  // {file: sha256}
  /// allan: the two-sided level of its bounds and spec verdicts (noise.json's "confidence");
  /// none for the other stages and for sessions recorded before the level was kept.
  std::optional<double> confidence = std::nullopt;
};

struct HistorySession {
  long long id = 0;
  std::string serial, name, date, operator_name, recorded_at, session_file, out_dir, inswb_version;
  int exit_code = 0;
  /// sha256 of the record as first made (recorder.cpp): the store writes a key once, so that a
  /// record pushed twice or retried after a lost answer lands once. Empty: no key.
  std::string record_key;
  std::vector<HistoryStage> stages;
  std::vector<HistoryFigure> figures;
};

/// One figure across the sessions, oldest first.
struct HistorySeries {
  HistoryFigure first;
  std::vector<double> values, sigmas;
  std::vector<std::string> dates;
  bool bounds_only = false;
  /// Sessions whose figure repeats an earlier session's to the last bit, value and σ: the same
  /// measurement processed again (one log in several folders), counted once.
  int repeats = 0;
};

/// Every figure of the sessions by "stage.name". A measured figure (σ > 0) bit-identical to one
/// already in its series is not another measurement of the unit: it is left out and counted in
/// `repeats`, so that copies of one result never narrow the scatter.
std::map<std::string, HistorySeries> history_series(const std::vector<HistorySession>& sessions);

/// The unit's history as `inswb history SERIAL --json` prints it: the sessions and, per figure,
/// its values, trend and repeatability.
nlohmann::json unit_history_json(const std::string& serial, const std::vector<HistorySession>& sessions);
/// `inswb history --all --json`: every unit's document, the units given as their sessions.
nlohmann::json fleet_history_json(const std::string& db, const std::vector<std::vector<HistorySession>>& units);
/// The same document's text, written to `out` one session at a time.
void write_unit_history_json(std::ostream& out, const std::string& serial, const std::vector<HistorySession>& sessions);

/// The unit's turn-on bias repeatability from `inswb history SERIAL --json` output: per triad the
/// RMS over its axes of the repeatability and its upper bound, and the number of sessions; a
/// triad whose axes are not all determined is left at 0. InputError naming the file otherwise.
align::UnitRepeatability load_unit_history(const std::string& path);

}  // namespace inswb::app
