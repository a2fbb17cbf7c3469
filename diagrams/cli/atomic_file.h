#pragma once
/// @file
/// Output files that are either absent, their old version, or complete.

#include <string>

namespace idlearn {

/// Writes `content` to `path` through a uniquely named temporary file in the same directory, flushed to
/// disk, and a rename. Throws std::runtime_error naming the path.
void WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace idlearn
