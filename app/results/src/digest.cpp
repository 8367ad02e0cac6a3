#include <openssl/evp.h>

#include <algorithm>
#include <fstream>
#include <inswb/app/digest.hpp>
#include <inswb/devices/error.hpp>
#include <memory>
#include <vector>

namespace inswb::app {
namespace {

using DigestContext = std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)>;

DigestContext new_sha256() {
  DigestContext ctx(EVP_MD_CTX_new(), &EVP_MD_CTX_free);
  EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr);
  return ctx;
}

std::string hex_digest(EVP_MD_CTX* ctx) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_DigestFinal_ex(ctx, digest, &len);
  static const char* kHex = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < len; ++i) {
    hex += kHex[digest[i] >> 4];
    hex += kHex[digest[i] & 15];
  }
  return hex;
}

constexpr std::size_t kChunk = std::size_t{4} << 20;

// Read in 4 MB pieces into one buffer: resident memory stays at the buffer, and reads beat a
// mapping here (1.4 against 0.8 GB/s on the 24 h log: faults and page drops cost more than the
// copy). Returns "" when stopped.
std::string sha256_until(const std::filesystem::path& path, const std::atomic<bool>* stop);

// A folder (a rosbag2 bag) is hashed as the list of its regular files, each "relative path
// sha256", in name order: renaming, adding or changing a file changes it.
std::string sha256_folder(const std::filesystem::path& path, const std::atomic<bool>* stop) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(path, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (it->is_regular_file()) files.push_back(it->path());
  }
  if (ec) throw InputError(path.string(), 0, 0, "cannot list the folder: " + ec.message());
  std::sort(files.begin(), files.end());
  std::string list;
  for (const auto& f : files) {
    const std::string hex = sha256_until(f, stop);
    if (hex.empty()) return "";
    list += std::filesystem::relative(f, path).generic_string() + " " + hex + "\n";
  }
  const DigestContext ctx = new_sha256();
  EVP_DigestUpdate(ctx.get(), list.data(), list.size());
  return hex_digest(ctx.get());
}

std::string sha256_until(const std::filesystem::path& path, const std::atomic<bool>* stop) {
  if (std::filesystem::is_directory(path)) return sha256_folder(path, stop);
  const DigestContext ctx = new_sha256();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, 0, "cannot open for reading");
  std::vector<char> buf(kChunk);
  while (in) {
    if (stop && *stop) return "";
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    EVP_DigestUpdate(ctx.get(), buf.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw InputError(path.string(), 0, 0, "read error while hashing: the provenance would be wrong");
  return hex_digest(ctx.get());
}

}  // namespace

std::string sha256_file(const std::filesystem::path& path) { return sha256_until(path, nullptr); }

std::string sha256_text(const std::string& text) {
  const DigestContext ctx = new_sha256();
  EVP_DigestUpdate(ctx.get(), text.data(), text.size());
  return hex_digest(ctx.get());
}

BackgroundDigest::BackgroundDigest(std::filesystem::path path) : path_(std::move(path)) {
  worker_ = std::thread([this] {
    try {
      hex_ = sha256_until(path_, &stop_);
    } catch (...) {
      failure_ = std::current_exception();
    }
  });
}

BackgroundDigest::~BackgroundDigest() {
  stop_ = true;
  if (worker_.joinable()) worker_.join();
}

std::string BackgroundDigest::get() {
  if (worker_.joinable()) worker_.join();
  if (failure_) std::rethrow_exception(failure_);
  return hex_;
}

}  // namespace inswb::app
