// The shader cache's entries (framework/shader/compiler.h): checked on read, written only whole.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include "framework/shader/compiler.h"

namespace {

namespace fs = std::filesystem;

struct CacheDir : testing::Test {
  fs::path dir = fs::temp_directory_path() / ("ser-cache-test-" + std::to_string(getpid()));
  std::vector<uint32_t> module = {0x07230203u, 0x00010400u, 0u, 8u, 0u, 0x11223344u, 0x55667788u};
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }
  std::string entry() const { return (dir / "x.spv").string(); }
};

TEST_F(CacheDir, RoundTrip) {
  ASSERT_TRUE(ser::writeShaderCacheEntry(entry(), module));
  std::vector<uint32_t> back;
  ASSERT_TRUE(ser::readShaderCacheEntry(entry(), back));
  EXPECT_EQ(back, module);
}

TEST_F(CacheDir, EveryCutIsAMiss) {
  ASSERT_TRUE(ser::writeShaderCacheEntry(entry(), module));
  const auto size = fs::file_size(entry());
  for (uintmax_t n = 0; n < size; ++n) {
    ASSERT_TRUE(ser::writeShaderCacheEntry(entry(), module));
    fs::resize_file(entry(), n);
    std::vector<uint32_t> back;
    EXPECT_FALSE(ser::readShaderCacheEntry(entry(), back)) << "cut to " << n << " bytes";
  }
}

TEST_F(CacheDir, EveryFlippedByteIsAMiss) {
  ASSERT_TRUE(ser::writeShaderCacheEntry(entry(), module));
  std::string bytes;
  {
    std::ifstream in(entry(), std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  for (size_t i = 0; i < bytes.size(); ++i) {
    std::string bad = bytes;
    bad[i] = static_cast<char>(bad[i] ^ 0x5a);
    std::ofstream(entry(), std::ios::binary | std::ios::trunc) << bad;
    std::vector<uint32_t> back;
    EXPECT_FALSE(ser::readShaderCacheEntry(entry(), back)) << "byte " << i << " changed";
  }
}

TEST_F(CacheDir, AHugeLengthIsAMissWithoutAllocating) {
  // A header that claims 2^60 words: rejected by the length checks, not by an allocation failure.
  std::string bytes = "SERSPV01";
  const uint64_t words = uint64_t{1} << 60, sum = 0;
  bytes.append(reinterpret_cast<const char*>(&words), 8).append(reinterpret_cast<const char*>(&sum), 8);
  bytes.append(64, '\0');
  std::ofstream(entry(), std::ios::binary | std::ios::trunc) << bytes;
  std::vector<uint32_t> back;
  EXPECT_FALSE(ser::readShaderCacheEntry(entry(), back));
}

TEST_F(CacheDir, AShortWriteIsNeverRenamedIntoPlace) {
  // The private file is /dev/full (through a link): every write fails, as on a full disk.
  const fs::path tmp = dir / "x.spv.tmp";
  fs::create_symlink("/dev/full", tmp);
  EXPECT_FALSE(ser::writeShaderCacheEntry(entry(), module, tmp.string()));
  EXPECT_FALSE(fs::exists(entry()));
  EXPECT_FALSE(fs::is_symlink(tmp));  // the link is gone, /dev/full is not
  EXPECT_TRUE(fs::exists("/dev/full"));
}

TEST_F(CacheDir, ABadEntryIsReplaced) {
  std::ofstream(entry(), std::ios::binary) << "random bytes, not a module";
  std::vector<uint32_t> back;
  EXPECT_FALSE(ser::readShaderCacheEntry(entry(), back));
  ASSERT_TRUE(ser::writeShaderCacheEntry(entry(), module));
  ASSERT_TRUE(ser::readShaderCacheEntry(entry(), back));
  EXPECT_EQ(back, module);
}

}  // namespace
