#include "folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <inswb/app/result_files.hpp>
#include <inswb/devices/error.hpp>

namespace inswb::session::detail {
namespace {

namespace fs = std::filesystem;

// Two paths that name one file: the same place after resolving links, or one inode.
bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ea, eb;
  const fs::path ca = fs::weakly_canonical(a, ea), cb = fs::weakly_canonical(b, eb);
  if (!ea && !eb && ca == cb) return true;
  if (ea || eb) {
    if (fs::absolute(a).lexically_normal() == fs::absolute(b).lexically_normal()) return true;
  }
  std::error_code ec;
  return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec) && !ec;
}

struct NamedFile {
  fs::path path;
  std::string what;
};

// Every file the session reads: the session file, recorded logs, scenarios, plans, references,
// the profile and the receiver's site file.
std::vector<NamedFile> session_inputs(const Session& s) {
  std::vector<NamedFile> in = {{s.file, "the session file"}};
  for (const SessionStage& st : s.stages) {
    for (const SessionLog& l : st.logs) {
      if (l.scenario.empty())
        in.push_back({l.file, "a log of the " + std::string(st.name()) + " stage"});
      else
        in.push_back({l.scenario, "a scenario of the " + std::string(st.name()) + " stage"});
    }
    for (const auto& f : st.inputs) in.push_back({f, "an input of the " + std::string(st.name()) + " stage"});
  }
  return in;
}

// Every file a run writes into DIR, with what writes it.
std::vector<NamedFile> session_results(const Session& s, const fs::path& dir) {
  std::vector<NamedFile> out;
  for (const SessionStage& st : s.stages) {
    for (const auto& o : st.outputs) out.push_back({dir / o, "the " + std::string(st.name()) + " stage's result " + o});
    for (const SessionLog& l : st.logs)
      if (!l.scenario.empty()) {
        out.push_back({l.file, "the simulation of " + l.scenario.filename().string()});
        out.push_back(
            {l.file.parent_path() / app::files::kTruth, "the simulation of " + l.scenario.filename().string()});
      }
  }
  for (const char* f : {app::files::kManifest, app::files::kHistory, app::files::kUnitHistory, ".inswb-run.lock"})
    out.push_back({dir / f, std::string("the session's ") + f});
  return out;
}

}  // namespace

FolderLock::FolderLock(const fs::path& dir) {
  const fs::path file = dir / ".inswb-run.lock";
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw InputError(file.string(), 0, 0, std::string("cannot open the folder's lock file: ") + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    char pid[32] = {0};
    const ssize_t n = ::pread(fd_, pid, sizeof pid - 1, 0);
    ::close(fd_);
    std::string holder = n > 0 ? std::string(pid, static_cast<std::size_t>(n)) : std::string();
    holder.erase(std::remove_if(holder.begin(), holder.end(), [](char c) { return c < '0' || c > '9'; }), holder.end());
    if (e == EWOULDBLOCK)
      throw InputError(dir.string(), 0, 0,
                       "another inswb run" + (holder.empty() ? std::string() : " (process " + holder + ")") +
                           " holds this folder (" + file.filename().string() +
                           "): one run at a time per folder; wait for it or give another -o");
    throw InputError(file.string(), 0, 0, std::string("cannot lock the folder: ") + std::strerror(e));
  }
  const std::string me = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) == 0) (void)!::pwrite(fd_, me.data(), me.size(), 0);
}

FolderLock::~FolderLock() { ::close(fd_); }

StageOutputs::StageOutputs(const fs::path& dir, const std::vector<std::string>& outputs) {
  for (const auto& o : outputs) {
    const fs::path file = dir / o;  // a plateau's result lies in a folder of its own: DIR/thermal/<name>/
    Kept k{file, file.parent_path() / ("." + file.filename().string() + ".inswb-prev-" + std::to_string(::getpid())),
           false};
    std::error_code ec;
    fs::remove(k.kept, ec);
    if (fs::exists(k.file, ec)) {
      fs::create_hard_link(k.file, k.kept, ec);  // the commands replace by renaming: the old file lives on here
      if (ec) fs::copy_file(k.file, k.kept, ec);
      if (ec)
        throw InputError(k.file.string(), 0, 0,
                         "cannot keep the previous result while the stage runs: " + ec.message());
      k.had = true;
    }
    kept_.push_back(k);
  }
}

StageOutputs::~StageOutputs() {
  std::error_code ec;
  for (const Kept& k : kept_) fs::remove(k.kept, ec);
}

void StageOutputs::restore() {
  std::error_code ec;
  for (const Kept& k : kept_) {
    if (k.had)
      fs::rename(k.kept, k.file, ec);
    else
      fs::remove(k.file, ec);
  }
}

// Before anything runs: no result of one stage may land on an input of another (an allan log kept
// in DIR as alignment.csv), and --junit must name neither an input nor a result.
void check_paths(const Session& s, const fs::path& dir, const fs::path& junit_arg, const fs::path& db) {
  const std::vector<NamedFile> inputs = session_inputs(s), results = session_results(s, dir);
  for (const NamedFile& in : inputs)
    for (const NamedFile& r : results)
      if (same_file(in.path, r.path))
        throw InputError(in.path.string(), 0, 0,
                         in.what + " would be replaced by " + r.what +
                             ": keep inputs out of the output folder under a result's name, or give another -o");
  if (junit_arg.empty()) return;
  const fs::path junit = fs::absolute(junit_arg);
  const std::string given = junit_arg.string();
  std::error_code ec;
  if (fs::is_directory(junit, ec)) throw InputError(given, 0, 0, "--junit names a folder: give the XML file's name");
  for (const NamedFile& f : inputs)
    if (same_file(junit, f.path))
      throw InputError(given, 0, 0, "--junit would overwrite " + f.what + ": give another file name");
  for (const NamedFile& f : results)
    if (same_file(junit, f.path))
      throw InputError(given, 0, 0, "--junit would overwrite " + f.what + ": give another file name");
  if (same_file(junit, dir / app::files::kReport) || same_file(junit, dir / app::files::kReportHtml) ||
      same_file(junit.parent_path(), dir / "figures"))
    throw InputError(given, 0, 0, "--junit would land among the report's files: give another file name");
  if (!db.empty())
    for (const char* suffix : {"", "-wal", "-shm", "-journal"})
      if (same_file(junit, db.string() + suffix))
        throw InputError(given, 0, 0, "--junit would overwrite the history database: give another file name");
}

}  // namespace inswb::session::detail
