#pragma once
// DIR/manifest.json (docs/sessions.md "Manifest"): what the last runs in a folder computed, from
// what, and what of it the history holds, so that a run skips what did not change.
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace inswb::session {

/// The last run of one stage.
struct StageRecord {
  std::string fingerprint;  // sha256 of what made the result (fingerprint.hpp)
  int exit_code = -1;
  double seconds = 0.0;
  std::string finished;  // ISO 8601 UTC; empty when not known
  std::vector<std::vector<std::string>> commands;
  std::map<std::string, std::string> outputs;  // result file -> sha256; empty unless exit 0
  /// The stage whose failure kept this one from running in the latest run (its results are then an
  /// earlier run's: the report says so); empty when the stage ran or was unchanged.
  std::string blocked_by;
};

/// An input file as last hashed: a file of the same size and modification time is not re-read.
struct FileRecord {
  std::uint64_t size = 0;
  long long mtime = 0;
  std::string sha256;
};

/// Per stage, the result files (-> sha256) recorded in one history database.
using RecordedResults = std::map<std::string, std::map<std::string, std::string>>;

/// A record the history could not take when the session ran (docs/history.md "When the server is
/// not there"): kept here until `inswb history push` or the next run writes it.
struct UnrecordedRecord {
  std::string reason;       // why it could not be written (libpq's or SQLite's words; never a password)
  std::string at;           // ISO 8601 UTC
  RecordedResults results;  // what the history holds once it is written
  nlohmann::json record;    // the session's record (recorder.hpp: record_json)
};

struct Manifest {
  std::string session, serial, inswb_version;
  std::string date, operator_name;                  // the session file's: the tests' date, for the report
  std::map<std::string, StageRecord> stages;        // by stage name
  std::map<std::string, std::string> simulations;   // simulated log -> fingerprint of its scenario
  std::map<std::string, FileRecord> files;          // input path -> record
  std::map<std::string, RecordedResults> recorded;  // history (HistoryLocation::key) -> what it holds
  std::map<std::string, std::vector<UnrecordedRecord>> unrecorded;  // history -> records waiting, oldest first
};

/// The previous run's manifest, or an empty one (every stage runs again) when there is none or
/// the file is not one this runner wrote (valid JSON of another shape included); the second case
/// is said on `err`.
Manifest load_manifest(const std::filesystem::path& path, std::ostream& err);
/// Written atomically.
void save_manifest(const std::filesystem::path& path, const Manifest& manifest);

}  // namespace inswb::session
