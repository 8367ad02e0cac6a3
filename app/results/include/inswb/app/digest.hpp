#pragma once
// SHA-256 of the inputs, the provenance of every result (OpenSSL's EVP interface).
#include <atomic>
#include <exception>
#include <filesystem>
#include <string>
#include <thread>

namespace inswb::app {

/// Lower-case hex SHA-256 of a file's bytes (of a folder, such as a rosbag2 bag: of the list of its
/// files' relative paths and hashes, in name order); InputError when it cannot be read.
std::string sha256_file(const std::filesystem::path& path);
/// Lower-case hex SHA-256 of a string.
std::string sha256_text(const std::string& text);

/// A file hashed on a thread of its own while the command computes: the hash of a 2.9 GB log
/// costs one core about two seconds, mostly hidden behind the command's single-threaded parts.
/// Destroying it unfinished stops the hashing within the next 4 MB.
class BackgroundDigest {
 public:
  explicit BackgroundDigest(std::filesystem::path path);
  ~BackgroundDigest();
  BackgroundDigest(const BackgroundDigest&) = delete;
  BackgroundDigest& operator=(const BackgroundDigest&) = delete;
  const std::filesystem::path& path() const { return path_; }
  /// The hex digest; rethrows what hashing threw (InputError for an unreadable file).
  std::string get();

 private:
  std::filesystem::path path_;
  std::atomic<bool> stop_{false};
  std::string hex_;
  std::exception_ptr failure_;
  std::thread worker_;
};

}  // namespace inswb::app
