// The inputs' SHA-256 (provenance), hashed in place or beside the computation.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <inswb/app/digest.hpp>
#include <inswb/devices/error.hpp>
#include <string>

namespace inswb::app {
namespace {

class Digest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("inswb_digest_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path write(const std::string& name, const std::string& bytes) {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
    return dir_ / name;
  }
  std::filesystem::path dir_;
};

// FIPS 180-2 appendix B.1 and the empty message.
constexpr const char* kAbc = "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad";
constexpr const char* kEmpty = "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855";

TEST_F(Digest, FilesHashToThePublishedValues) {
  EXPECT_EQ(sha256_file(write("abc", "abc")), kAbc);
  EXPECT_EQ(sha256_file(write("empty", "")), kEmpty);
  EXPECT_EQ(sha256_text("abc"), kAbc);
  BackgroundDigest abc(dir_ / "abc");
  EXPECT_EQ(abc.get(), kAbc);
  EXPECT_EQ(abc.get(), kAbc);  // asking twice is fine
}

TEST_F(Digest, ALongFileHashesTheSameInTheBackgroundAsInPlace) {
  std::string bytes(5 * (1 << 20) + 123, '\0');  // several megabyte chunks and a partial one
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>((i * 2654435761u) >> 24);
  const auto path = write("long", bytes);
  BackgroundDigest background(path);
  EXPECT_EQ(background.get(), sha256_file(path));
  EXPECT_EQ(background.get(), sha256_text(bytes));
}

TEST_F(Digest, AMissingFileFailsWhenTheDigestIsAskedFor) {
  BackgroundDigest missing(dir_ / "nope.bin");
  EXPECT_THROW(missing.get(), InputError);
  EXPECT_THROW(sha256_file(dir_ / "nope.bin"), InputError);
}

}  // namespace
}  // namespace inswb::app
