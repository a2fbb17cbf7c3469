#pragma once
/// @file
/// The "[done/total] runs done" progress report of a sweep, fit for a terminal and for a log file.

#include <cstdio>

namespace idlearn {

/// On a terminal, redraws one line in place after every run. Redirected to a file or pipe, prints a
/// short line each time another 10% of the runs is done (and at the end), one line each.
class ProgressLine {
 public:
  /// Reports to `stream`; `terminal` says whether it is a terminal (see IsTerminal()).
  ProgressLine(std::FILE* stream, bool terminal) : stream_(stream), terminal_(terminal) {}
  /// Whether `stream` is attached to a terminal.
  static bool IsTerminal(std::FILE* stream);
  /// Reports that `done` of `total` runs are done.
  void Report(int done, int total);

 private:
  std::FILE* stream_;
  bool terminal_;
  int last_decile_ = 0;
};

}  // namespace idlearn
