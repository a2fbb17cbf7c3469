#include "diagrams/cli/progress_line.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

namespace idlearn {
namespace {

/// Everything written to `file` so far.
std::string Contents(std::FILE* file) {
  std::fflush(file);
  std::rewind(file);
  std::string text;
  for (int c = std::fgetc(file); c != EOF; c = std::fgetc(file)) text.push_back(static_cast<char>(c));
  return text;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  for (char c : text) {
    if (c == '\n') {
      lines.push_back(line);
      line.clear();
    } else {
      line.push_back(c);
    }
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

TEST(ProgressLineTest, RedirectedItPrintsOneShortLineEveryTenPercent) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  EXPECT_FALSE(ProgressLine::IsTerminal(file));
  ProgressLine progress(file, false);
  for (int done = 1; done <= 216; ++done) progress.Report(done, 216);
  const std::string text = Contents(file);
  std::fclose(file);
  EXPECT_EQ(text.find('\r'), std::string::npos) << "no carriage returns in a log file";
  const std::vector<std::string> lines = Lines(text);
  ASSERT_EQ(lines.size(), 10u) << text;
  EXPECT_EQ(lines.front(), "  [22/216] runs done (10%)");
  EXPECT_EQ(lines[4], "  [108/216] runs done (50%)");
  EXPECT_EQ(lines.back(), "  [216/216] runs done (100%)");
}

TEST(ProgressLineTest, RedirectedAShortSweepReportsEveryRunOnce) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  ProgressLine progress(file, false);
  for (int done = 1; done <= 3; ++done) progress.Report(done, 3);
  const std::vector<std::string> lines = Lines(Contents(file));
  std::fclose(file);
  EXPECT_EQ(lines, (std::vector<std::string>{"  [1/3] runs done (33%)", "  [2/3] runs done (66%)",
                                             "  [3/3] runs done (100%)"}));
}

TEST(ProgressLineTest, OnATerminalItRedrawsOneLineInPlace) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  ProgressLine progress(file, true);
  for (int done = 1; done <= 5; ++done) progress.Report(done, 5);
  const std::string text = Contents(file);
  std::fclose(file);
  EXPECT_EQ(text,
            "\r  [   1/5] runs done\r  [   2/5] runs done\r  [   3/5] runs done\r  [   4/5] runs done"
            "\r  [   5/5] runs done\n");
}

}  // namespace
}  // namespace idlearn
