// SweepShard: K/N parsing and ranges, and the shards' runs: disjoint, together the sweep, stable.

#include "diagrams/cli/sweep_shard.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "diagrams/config_error.h"

namespace idlearn {
namespace {

/// The message of the ConfigError `f` throws (empty if it throws none).
template <class F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SweepShardTest, ParsesKOfNOneBased) {
  const SweepShard shard = SweepShard::Parse("2/5");
  EXPECT_EQ(shard.index(), 2);
  EXPECT_EQ(shard.count(), 5);
  EXPECT_EQ(shard.ToString(), "2/5");
  EXPECT_EQ(shard.FolderName(), "shard-2-of-5");
  EXPECT_EQ(SweepShard::Parse("1/1").count(), 1);
}

TEST(SweepShardTest, RefusesMalformedTextAndOutOfRangeKNamingTheOptionAndTheRange) {
  for (const std::string text : {"", "3", "a/b", "1/", "/2", "1/2/3", "-1/2", "1.5/2", " 1/2", "1/2x"}) {
    const std::string error = ErrorOf([&] { SweepShard::Parse(text); });
    EXPECT_NE(error.find("--shard '" + text + "'"), std::string::npos) << text << ": " << error;
    EXPECT_NE(error.find("1 <= K <= N"), std::string::npos) << error;
  }
  const std::string zero = ErrorOf([] { SweepShard::Parse("0/3"); });
  EXPECT_NE(zero.find("--shard 0/3"), std::string::npos) << zero;
  EXPECT_NE(zero.find("[1, 3]"), std::string::npos) << zero;
  EXPECT_NE(ErrorOf([] { SweepShard::Parse("4/3"); }).find("[1, 3]"), std::string::npos);
  EXPECT_NE(ErrorOf([] { SweepShard::Parse("0/0"); }).find("--shard 0/0: N must be at least 1"), std::string::npos);
}

TEST(SweepShardTest, RefusesMoreShardsThanRunsNamingTheAllowedRange) {
  const std::string error = ErrorOf([] { SweepShard::Parse("1/7").Runs(6); });
  EXPECT_NE(error.find("--shard 1/7"), std::string::npos) << error;
  EXPECT_NE(error.find("N in [1, 6]"), std::string::npos) << error;
  EXPECT_EQ(SweepShard(6, 6).Runs(6), (std::vector<std::size_t>{5}));
}

TEST(SweepShardTest, ShardsAreRoundRobinDisjointAndTogetherEveryRunOnce) {
  for (std::size_t runs : {1u, 2u, 7u, 216u}) {
    for (int count = 1; count <= static_cast<int>(std::min<std::size_t>(runs, 9)); ++count) {
      std::vector<int> seen(runs, 0);
      for (int index = 1; index <= count; ++index) {
        const SweepShard shard(index, count);
        std::size_t previous = 0;
        bool first = true;
        for (const std::size_t run : shard.Runs(runs)) {
          ASSERT_LT(run, runs);
          EXPECT_EQ(run % count, static_cast<std::size_t>(index - 1)) << "run " << run << " in shard " << index;
          EXPECT_TRUE(shard.Contains(run));
          EXPECT_TRUE(first || run > previous) << "ascending";
          previous = run;
          first = false;
          ++seen[run];
        }
      }
      for (std::size_t run = 0; run < runs; ++run) {
        EXPECT_EQ(seen[run], 1) << "run " << run << " of " << runs << " in " << count << " shards";
      }
    }
  }
}

TEST(SweepShardTest, AssignmentDependsOnlyOnTheRunIndexAndN) {
  // Stable: the runs of shard 2/4 of a 10-run sweep are those of a 12-run sweep below 10, and the same on
  // every call.
  EXPECT_EQ(SweepShard(2, 4).Runs(10), (std::vector<std::size_t>{1, 5, 9}));
  EXPECT_EQ(SweepShard(2, 4).Runs(12), (std::vector<std::size_t>{1, 5, 9}));
  EXPECT_EQ(SweepShard(2, 4).Runs(10), SweepShard::Parse("2/4").Runs(10));
  EXPECT_EQ(SweepShard(3, 3).Runs(7), (std::vector<std::size_t>{2, 5}));
}

}  // namespace
}  // namespace idlearn
