#pragma once
// Private: what makes a stage's result what it is, and whether the result in the folder is still
// that result.
#include <filesystem>
#include <inswb/session/manifest.hpp>
#include <inswb/session/session.hpp>
#include <map>
#include <string>

namespace inswb::session::detail {

// Content hashes of the files a stage reads; a file whose size and modification time match the
// manifest's record keeps its recorded hash (a 4 GB log is not re-read to learn it is unchanged).
class FileHashes {
 public:
  explicit FileHashes(std::map<std::string, FileRecord> known) : known_(std::move(known)) {}
  /// InputError naming the file when it cannot be read.
  std::string of(const std::filesystem::path& file);
  const std::map<std::string, FileRecord>& records() const { return known_; }

 private:
  std::map<std::string, FileRecord> known_;
};

/// sha256 of the version, the stage's command lines, its logs' and inputs' content and its upstream
/// stages' recorded results.
std::string fingerprint(const SessionStage& stage, FileHashes& hashes,
                        const std::map<std::string, StageRecord>& stages);

/// Every result file of the stage is in `dir` with the content the record holds.
bool outputs_intact(const SessionStage& stage, const StageRecord& record, const std::filesystem::path& dir);

}  // namespace inswb::session::detail
