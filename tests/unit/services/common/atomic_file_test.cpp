// The one atomic file write: the bytes land whole, a failure leaves the old file and no
// temporary behind, and the message names the path, the call and the errno text.
#include "services/common/atomic_file.hpp"
#include "services/common/error.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using swarmtwin::AtomicTempPath;
using swarmtwin::Error;
using swarmtwin::ErrorCode;
using swarmtwin::WriteFileAtomically;

namespace {

std::string Read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("swarmtwin_atomic_file_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The names in the folder: proves that no temporary was left behind.
  std::vector<std::string> Listing() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path dir_;
};

}  // namespace

TEST_F(AtomicFileTest, TheTemporaryIsAHiddenFileBesideTheTarget) {
  EXPECT_EQ(AtomicTempPath("/a/b/report.json"), fs::path("/a/b/.report.json.tmp"));
  EXPECT_EQ(AtomicTempPath("report.json"), fs::path("./.report.json.tmp"));
}

TEST_F(AtomicFileTest, WritesTheBytesAndLeavesOnlyTheTarget) {
  const std::string bytes("a\0b\nc", 5);
  WriteFileAtomically(dir_ / "out.bin", bytes);
  EXPECT_EQ(Read(dir_ / "out.bin"), bytes);
  EXPECT_EQ(Listing(), std::vector<std::string>{"out.bin"});
}

TEST_F(AtomicFileTest, ReplacesAnExistingFileWhole) {
  WriteFileAtomically(dir_ / "out.txt", std::string(10000, 'x'));
  WriteFileAtomically(dir_ / "out.txt", "short");
  EXPECT_EQ(Read(dir_ / "out.txt"), "short");
  EXPECT_EQ(Listing(), std::vector<std::string>{"out.txt"});
}

TEST_F(AtomicFileTest, WritesAnEmptyFile) {
  WriteFileAtomically(dir_ / "empty", "");
  ASSERT_TRUE(fs::exists(dir_ / "empty"));
  EXPECT_EQ(fs::file_size(dir_ / "empty"), 0u);
}

TEST_F(AtomicFileTest, AMissingFolderThrowsNamingThePathTheCallAndTheErrnoText) {
  const fs::path path = dir_ / "no-such-folder" / "out.txt";
  try {
    WriteFileAtomically(path, "bytes");
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInternal);
    EXPECT_EQ(std::string(e.what()), "WriteFileAtomically(" + path.string() +
                                         "): open(.out.txt.tmp) failed: No such file or directory");
  }
}

TEST_F(AtomicFileTest, AFailedRenameKeepsWhatWasThereAndRemovesTheTemporary) {
  // A non-empty folder where the file should go: rename(2) refuses to replace it.
  fs::create_directories(dir_ / "taken");
  WriteFileAtomically(dir_ / "taken" / "inside", "kept");
  try {
    WriteFileAtomically(dir_ / "taken", "bytes");
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("WriteFileAtomically(" + (dir_ / "taken").string() +
                                         "): rename(.taken.tmp) failed: "),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(Read(dir_ / "taken" / "inside"), "kept");
  EXPECT_EQ(Listing(), std::vector<std::string>{"taken"});
}

TEST_F(AtomicFileTest, AWriterThatOpensItsOwnFileWritesTheTemporaryAndThePathGetsIt) {
  fs::path seen;
  WriteFileAtomically(dir_ / "seek.mcap", [&](const fs::path& temp) {
    seen = temp;
    std::ofstream(temp, std::ios::binary) << "written by name";
  });
  EXPECT_EQ(seen, AtomicTempPath(dir_ / "seek.mcap"));
  EXPECT_EQ(Read(dir_ / "seek.mcap"), "written by name");
  EXPECT_EQ(Listing(), std::vector<std::string>{"seek.mcap"});
}

TEST_F(AtomicFileTest, AWriterThatThrowsLeavesTheOldFileAndNoTemporaryAndItsErrorPropagates) {
  WriteFileAtomically(dir_ / "seek.mcap", "old");
  EXPECT_THROW(WriteFileAtomically(dir_ / "seek.mcap",
                                   [&](const fs::path& temp) {
                                     std::ofstream(temp, std::ios::binary) << "half";
                                     throw std::runtime_error("disk went away");
                                   }),
               std::runtime_error);
  EXPECT_EQ(Read(dir_ / "seek.mcap"), "old");
  EXPECT_EQ(Listing(), std::vector<std::string>{"seek.mcap"});
}

TEST_F(AtomicFileTest, AWriterThatCreatesNoFileThrowsNamingTheTemporary) {
  try {
    WriteFileAtomically(dir_ / "never", [](const fs::path&) {});
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "WriteFileAtomically(" + (dir_ / "never").string() +
                                         "): open(.never.tmp) failed: No such file or directory");
  }
  EXPECT_TRUE(Listing().empty());
}
