#pragma once
/// @file
/// A GoogleTest fixture that runs the built `idlearn` program as a child process in a fresh scratch
/// directory (removed with everything in it after the test), capturing exit code, stdout and stderr.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace idlearn::testing {

/// The whole text of `path` (empty if it cannot be read).
inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream stream(path);
  std::stringstream text;
  text << stream.rdbuf();
  return text.str();
}

/// Output of one invocation of the program.
struct Invocation {
  int exit_code = -1;
  std::string out, err;
};

/// A fresh scratch directory, removed with everything in it at the end of the test.
class IdlearnProgramTest : public ::testing::Test {
 protected:
  void SetUp() override {
    binary_ = std::filesystem::path(IDLEARN_BINARY_DIR) / "bin" / "idlearn";
    ASSERT_TRUE(std::filesystem::exists(binary_)) << binary_ << " is not built (make idlearn)";
    static int counter = 0;
    scratch_ = std::filesystem::temp_directory_path() /
               ("idlearn_cli_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(scratch_);
    std::filesystem::create_directories(scratch_);
  }
  void TearDown() override {
    std::error_code ignored;
    std::filesystem::remove_all(scratch_, ignored);
  }

  /// Runs the program with `arguments` (each passed as one shell word) from the scratch directory.
  Invocation Invoke(const std::vector<std::string>& arguments) {
    std::string command = "cd '" + scratch_.string() + "' && '" + binary_.string() + "'";
    for (const std::string& argument : arguments) command += " '" + argument + "'";
    const std::filesystem::path out = scratch_ / "stdout.txt", err = scratch_ / "stderr.txt";
    command += " >'" + out.string() + "' 2>'" + err.string() + "'";
    const int status = std::system(command.c_str());
    Invocation result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.out = ReadFile(out);
    result.err = ReadFile(err);
    std::filesystem::remove(out);
    std::filesystem::remove(err);
    return result;
  }

  /// Names of the entries of `directory`.
  static std::set<std::string> Entries(const std::filesystem::path& directory) {
    std::set<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(directory))
      names.insert(entry.path().filename().string());
    return names;
  }

  std::filesystem::path binary_;
  std::filesystem::path scratch_;
};

}  // namespace idlearn::testing
