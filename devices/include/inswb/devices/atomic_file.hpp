#pragma once
// A file that appears under its final name only when complete: written to a temporary name in
// the same folder and renamed into place by commit(). Destroyed uncommitted (an exception, a
// failed check), it removes the temporary file, so a failed run leaves nothing half-written.
#include <filesystem>
#include <fstream>
#include <initializer_list>

namespace inswb {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path final_path, bool binary = false);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  /// Flushes, checks the stream and renames into place; throws InputError on any failure, and
  /// Cancelled (removing the temporary file) after Ctrl-C.
  void commit();
  const std::filesystem::path& temp_path() const { return temp_; }

 private:
  friend void commit_all(std::initializer_list<AtomicFile*> files);
  void flush_and_check();
  void rename_into_place();
  std::filesystem::path final_;
  std::filesystem::path temp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// A set of result files that appear together or not at all: every stream is flushed and
/// checked, cancellation is looked at once, then all are renamed into place.
void commit_all(std::initializer_list<AtomicFile*> files);

/// Creates the folder that result files go into (and its parents); InputError naming it when it
/// exists as a file (often the input, given to -o by mistake) or cannot be created.
void create_output_folder(const std::filesystem::path& dir);

}  // namespace inswb
