#pragma once
// A file that appears under its final name only when complete: written to a temporary name in
// the same folder and renamed into place by commit(). Destroyed uncommitted (an exception, a
// failed check), it removes the temporary file, so a failed run leaves nothing half-written.
#include <filesystem>
#include <fstream>

namespace inswb {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path final_path, bool binary = false);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  /// Flushes, checks the stream and renames into place; throws InputError on any failure.
  void commit();
  const std::filesystem::path& temp_path() const { return temp_; }

 private:
  std::filesystem::path final_;
  std::filesystem::path temp_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace inswb
