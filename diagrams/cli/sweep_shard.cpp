#include "diagrams/cli/sweep_shard.h"

#include <fmt/format.h>

#include <cctype>

#include "diagrams/config_error.h"

namespace idlearn {
namespace {

constexpr const char* kShardForm = "expected K/N, two integers with 1 <= K <= N (e.g. --shard 2/8)";

/// Whether `text` is a non-empty run of at most 9 decimal digits; its value in `value`.
bool ParseCount(const std::string& text, int& value) {
  if (text.empty() || text.size() > 9) return false;
  value = 0;
  for (const char c : text) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
    value = value * 10 + (c - '0');
  }
  return true;
}

}  // namespace

SweepShard::SweepShard(int index, int count) : index_(index), count_(count) {
  if (count < 1) throw ConfigError(fmt::format("--shard {}/{}: N must be at least 1", index, count));
  if (index < 1 || index > count) {
    throw ConfigError(
        fmt::format("--shard {}/{}: K must be an integer in [1, {}] (K is 1-based)", index, count, count));
  }
}

SweepShard SweepShard::Parse(const std::string& text) {
  const auto slash = text.find('/');
  int index = 0, count = 0;
  if (slash == std::string::npos || !ParseCount(text.substr(0, slash), index) ||
      !ParseCount(text.substr(slash + 1), count)) {
    throw ConfigError("--shard '" + text + "': " + kShardForm);
  }
  return SweepShard(index, count);
}

std::vector<std::size_t> SweepShard::Runs(std::size_t sweep_runs) const {
  if (static_cast<std::size_t>(count_) > sweep_runs) {
    throw ConfigError(fmt::format("--shard {}: N = {} exceeds the sweep's {} run(s) (allowed: N in [1, {}])",
                                  ToString(), count_, sweep_runs, sweep_runs));
  }
  std::vector<std::size_t> runs;
  for (std::size_t run = static_cast<std::size_t>(index_ - 1); run < sweep_runs; run += count_) runs.push_back(run);
  return runs;
}

std::string SweepShard::ToString() const { return fmt::format("{}/{}", index_, count_); }

std::string SweepShard::FolderName() const { return fmt::format("shard-{}-of-{}", index_, count_); }

}  // namespace idlearn
