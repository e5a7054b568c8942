// The input files' common parts: messages that start "FILE:LINE: ", list files read with their line
// numbers, directories refused, bytes made printable, case name patterns told apart.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "framework/core/input_error.h"

namespace ser {
namespace {

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

class ListFile : public testing::Test {
 protected:
  void SetUp() override {
    path_ = std::filesystem::temp_directory_path() / ("ser-input-error-test-" + std::to_string(::getpid()));
  }
  void TearDown() override { std::filesystem::remove_all(path_); }
  std::string write(const std::string& text) {
    std::ofstream(path_) << text;
    return path_.string();
  }
  std::filesystem::path path_;
};

TEST(InputError, NamesTheFileAndTheLine) {
  EXPECT_EQ(messageOf([] { throwInputError("fails.txt", 7, "bad status"); }), "fails.txt:7: bad status");
  EXPECT_EQ(messageOf([] { throwInputError("fails.txt", 0, "cannot read"); }), "fails.txt: cannot read");
}

TEST_F(ListFile, LeavesOutBlanksAndCommentsAndKeepsLineNumbers) {
  const auto lines = readListFile(write("# header\n\n  core.smoke.a  \nscene.b # why\n\t\r\nlast"));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].number, 3u);
  EXPECT_EQ(lines[0].text, "core.smoke.a");
  EXPECT_EQ(lines[1].number, 4u);
  EXPECT_EQ(lines[1].text, "scene.b");
  EXPECT_EQ(lines[2].number, 6u);
  EXPECT_EQ(lines[2].text, "last");
}

TEST_F(ListFile, AMissingFileOrADirectoryIsAnInputError) {
  EXPECT_EQ(messageOf([&] { readListFile(path_.string()); }).rfind(path_.string() + ": cannot read: ", 0), 0u);
  std::filesystem::create_directory(path_);
  EXPECT_EQ(messageOf([&] { readListFile(path_.string()); }), path_.string() + ": is a directory, not a file");
  EXPECT_EQ(messageOf([&] { rejectDirectory(path_.string()); }), path_.string() + ": is a directory, not a file");
}

TEST(Printable, EscapesControlAndNonAsciiBytesAndCuts) {
  EXPECT_EQ(printable("a\tb\x7f\xc3\xa9"), "a\\x09b\\x7f\\xc3\\xa9");
  EXPECT_EQ(printable("abcdef", 3), "abc...");
  EXPECT_EQ(printable("abc", 3), "abc");
}

TEST(CasePattern, LettersDigitsDotsUnderscoresAndWildcardsOnly) {
  EXPECT_TRUE(isCasePattern("ser.ext.*"));
  EXPECT_TRUE(isCasePattern("scene.multi_instance"));
  EXPECT_TRUE(isCasePattern("ser.?xt.reorder.hint.bits_1?.*"));
  EXPECT_FALSE(isCasePattern(""));
  EXPECT_FALSE(isCasePattern("ser.ext.a,Fail"));
  EXPECT_FALSE(isCasePattern("core.smoke.*-core.x"));
  EXPECT_FALSE(isCasePattern("a b"));
}

}  // namespace
}  // namespace ser
