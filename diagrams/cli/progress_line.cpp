#include "diagrams/cli/progress_line.h"

#include <unistd.h>

namespace idlearn {

bool ProgressLine::IsTerminal(std::FILE* stream) { return ::isatty(::fileno(stream)) == 1; }

void ProgressLine::Report(int done, int total) {
  if (total <= 0) return;
  if (terminal_) {
    std::fprintf(stream_, "\r  [%4d/%d] runs done%s", done, total, done == total ? "\n" : "");
  } else {
    const int decile = static_cast<int>((10LL * done) / total);
    if (decile <= last_decile_ && done != total) return;
    if (done == total && last_decile_ == 10) return;
    last_decile_ = decile;
    std::fprintf(stream_, "  [%d/%d] runs done (%d%%)\n", done, total, static_cast<int>((100LL * done) / total));
  }
  std::fflush(stream_);
}

}  // namespace idlearn
