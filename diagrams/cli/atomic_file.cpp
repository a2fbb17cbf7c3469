#include "diagrams/cli/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <stdexcept>

namespace idlearn {

void WriteFileAtomically(const std::string& path, const std::string& content) {
  // A name unique to this process and call, so concurrent writers never share a temporary file.
  static std::atomic<unsigned> counter{0};
  const std::string temporary =
      path + ".partial-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1));
  std::FILE* file = std::fopen(temporary.c_str(), "wb");
  if (file == nullptr) throw std::runtime_error("cannot write '" + path + "' (creating '" + temporary + "' failed)");
  const bool written = std::fwrite(content.data(), 1, content.size(), file) == content.size() &&
                       std::fflush(file) == 0 && ::fsync(::fileno(file)) == 0;
  if (std::fclose(file) != 0 || !written) {
    std::remove(temporary.c_str());
    throw std::runtime_error("cannot write '" + path + "' (writing '" + temporary + "' failed)");
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw std::runtime_error("cannot write '" + path + "' (renaming '" + temporary + "' failed)");
  }
}

}  // namespace idlearn
