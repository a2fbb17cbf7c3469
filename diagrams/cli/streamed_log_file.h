#pragma once
/// @file
/// A run's CSV log, streamed to a temporary file while the run goes and renamed into place when it ends.

#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace idlearn {

/// The file `path`, written through the stream() as a run goes: the text goes to a uniquely named
/// temporary file "<path>.partial-<pid>-<n>" in the same directory (through a 1 MiB buffer, so writing a
/// row never allocates), and Commit() flushes it and renames it to `path`. An uncommitted file is removed
/// by the destructor, so a log is either absent, its old version, or complete.
class StreamedLogFile {
 public:
  /// Creates the directory of `path` if missing and opens the temporary file; throws std::runtime_error
  /// naming the path if it cannot.
  explicit StreamedLogFile(std::string path);
  StreamedLogFile(const StreamedLogFile&) = delete;
  StreamedLogFile& operator=(const StreamedLogFile&) = delete;
  ~StreamedLogFile();

  std::ostream& stream() { return stream_; }
  /// Flushes, closes and renames the file to its path; throws std::runtime_error naming it on failure.
  void Commit();

 private:
  std::string path_;
  std::string temporary_;
  std::vector<char> buffer_;
  std::ofstream stream_;
  bool committed_ = false;
};

}  // namespace idlearn
