#include "diagrams/cli/atomic_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

/// A fresh empty directory, removed at the end of the test.
class ScratchDirectory {
 public:
  ScratchDirectory() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("idlearn_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  const std::filesystem::path& path() const { return path_; }
  std::vector<std::string> Entries() const {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(path_)) names.push_back(entry.path().filename());
    return names;
  }

 private:
  std::filesystem::path path_;
};

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>());
}

TEST(AtomicFileTest, WritesAndReplacesTheWholeContent) {
  ScratchDirectory dir;
  const std::string path = (dir.path() / "summary.json").string();
  std::string content = "line one\r\nline two\n";
  content.push_back('\0');
  content += std::string(1 << 20, 'x');  // larger than any stream buffer
  content += "end";
  WriteFileAtomically(path, content);
  EXPECT_EQ(ReadFile(path), content);
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"summary.json"});

  WriteFileAtomically(path, "short\n");  // shorter: nothing of the old version may remain
  EXPECT_EQ(ReadFile(path), "short\n");
  WriteFileAtomically(path, "");
  EXPECT_TRUE(std::filesystem::exists(path));
  EXPECT_EQ(ReadFile(path), "");
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"summary.json"});  // no .partial left behind
}

TEST(AtomicFileTest, ReportsAnUnwritablePath) {
  ScratchDirectory dir;
  const std::string missing = (dir.path() / "no_such_directory" / "table.md").string();
  EXPECT_THROWS_MESSAGE(WriteFileAtomically(missing, "content"), std::runtime_error, missing);
  EXPECT_FALSE(std::filesystem::exists(missing));

  // The target is a directory: the rename fails, the old target stays and the temporary is removed.
  const std::filesystem::path target = dir.path() / "occupied";
  std::filesystem::create_directory(target);
  EXPECT_THROWS_MESSAGE(WriteFileAtomically(target.string(), "content"), std::runtime_error, target.string());
  EXPECT_TRUE(std::filesystem::is_directory(target));
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"occupied"});
}

}  // namespace
}  // namespace idlearn
