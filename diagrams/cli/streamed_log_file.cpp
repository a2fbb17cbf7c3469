#include "diagrams/cli/streamed_log_file.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace idlearn {

StreamedLogFile::StreamedLogFile(std::string path) : path_(std::move(path)), buffer_(std::size_t{1} << 20) {
  static std::atomic<unsigned> counter{0};
  temporary_ = path_ + ".partial-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1));
  const std::filesystem::path folder = std::filesystem::path(path_).parent_path();
  std::error_code error;
  if (!folder.empty()) std::filesystem::create_directories(folder, error);
  stream_.rdbuf()->pubsetbuf(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  stream_.open(temporary_, std::ios::binary | std::ios::trunc);
  if (!stream_) throw std::runtime_error("cannot write '" + path_ + "' (creating '" + temporary_ + "' failed)");
}

StreamedLogFile::~StreamedLogFile() {
  if (committed_) return;
  stream_.close();
  std::remove(temporary_.c_str());
}

void StreamedLogFile::Commit() {
  stream_.flush();
  const bool written = static_cast<bool>(stream_);
  stream_.close();
  if (!written || stream_.fail()) {
    std::remove(temporary_.c_str());
    committed_ = true;
    throw std::runtime_error("cannot write '" + path_ + "' (writing '" + temporary_ + "' failed)");
  }
  if (std::rename(temporary_.c_str(), path_.c_str()) != 0) {
    std::remove(temporary_.c_str());
    committed_ = true;
    throw std::runtime_error("cannot write '" + path_ + "' (renaming '" + temporary_ + "' failed)");
  }
  committed_ = true;
}

}  // namespace idlearn
