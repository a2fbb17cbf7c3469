#pragma once
/// @file
/// One of N disjoint slices of a sweep (`idlearn run --shard K/N`), so that a sweep can run on N machines.

#include <cstddef>
#include <string>
#include <vector>

namespace idlearn {

/// Shard K of N (K 1-based): the runs i of the full sweep with i mod N = K - 1. Round robin, so every
/// shard gets a share of each axis' values (the expensive and the cheap runs alike) and the assignment of a
/// run depends on its index and N only. The N shards together hold every run exactly once.
class SweepShard {
 public:
  /// Shard `index` of `count`; throws ConfigError naming `--shard` unless 1 <= index <= count.
  SweepShard(int index, int count);
  /// Parses "K/N" (two integers, 1 <= K <= N); throws ConfigError naming `--shard`, the text and the
  /// allowed range.
  static SweepShard Parse(const std::string& text);

  int index() const { return index_; }  ///< K, in [1, count()]
  int count() const { return count_; }  ///< N
  /// Whether run `run` (an index of the full sweep) belongs to this shard.
  bool Contains(std::size_t run) const { return run % static_cast<std::size_t>(count_) == std::size_t(index_ - 1); }
  /// The indices (in the full sweep, ascending) of this shard's runs of a sweep of `sweep_runs` runs.
  /// Throws ConfigError naming `--shard` and the allowed range of N if N exceeds `sweep_runs` (a shard
  /// would be empty).
  std::vector<std::size_t> Runs(std::size_t sweep_runs) const;
  /// "K/N".
  std::string ToString() const;
  /// "shard-K-of-N", the name of the shard's default output folder.
  std::string FolderName() const;

 private:
  int index_;
  int count_;
};

}  // namespace idlearn
