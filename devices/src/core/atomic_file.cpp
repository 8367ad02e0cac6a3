#include <unistd.h>

#include <inswb/devices/atomic_file.hpp>
#include <inswb/devices/cancel.hpp>
#include <inswb/devices/error.hpp>

namespace inswb {

AtomicFile::AtomicFile(std::filesystem::path final_path, bool binary)
    : final_(std::move(final_path)),
      temp_(final_.parent_path() / ("." + final_.filename().string() + ".inswb-tmp-" + std::to_string(::getpid()))) {
  out_.open(temp_, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
  if (!out_) throw InputError(final_.string(), 0, 0, "cannot create the output file (does the folder exist?)");
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  out_.close();
  std::error_code ec;
  std::filesystem::remove(temp_, ec);
}

void AtomicFile::flush_and_check() {
  out_.flush();
  if (!out_) throw InputError(final_.string(), 0, 0, "write failed (disk full?)");
  out_.close();
}

void AtomicFile::commit() {
  flush_and_check();
  throw_if_cancelled();
  rename_into_place();
}

void commit_all(std::initializer_list<AtomicFile*> files) {
  for (AtomicFile* f : files) f->flush_and_check();
  throw_if_cancelled();
  for (AtomicFile* f : files) f->rename_into_place();
}

void AtomicFile::rename_into_place() {
  std::error_code ec;
  std::filesystem::rename(temp_, final_, ec);
  if (ec) throw InputError(final_.string(), 0, 0, "cannot rename the finished file into place: " + ec.message());
  committed_ = true;
}

void create_output_folder(const std::filesystem::path& dir) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec))
    throw InputError(dir.string(), 0, 0, "is a file, not an output folder: give -o a folder for the results");
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir.string(), 0, 0, "cannot create the output folder: " + ec.message());
}

}  // namespace inswb
