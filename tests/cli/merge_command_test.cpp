// `idlearn run --shard K/N` and `idlearn merge`: the shards of a sweep hold each run once under its global
// index, and their merge equals the unsharded run's summary.json and table.md but for wall times; every
// invalid shard or set of shards is refused with exit code 2 and nothing written.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "tests/cli/idlearn_program_fixture.h"
#include "tests/cli/wall_time_free_outputs.h"

namespace idlearn {
namespace {

namespace fs = std::filesystem;
using testing::Invocation;
using testing::ReadFile;
using testing::SummaryWithoutWallTimes;
using testing::TableWithoutWallTimes;

/// A planar sweep of 6 runs (variant x seed), 0.2 s each, with CSV logs.
const std::vector<std::string> kPlanarSweep = {
    "planar_single",      "--set", "duration_sec=0.2", "--set",  "sweep.variant=[CONST, GP+CONST]", "--set",
    "sweep.seed=[1,2,3]", "--set", "log_csv=true",     "--quiet"};

class ShardedSweepTest : public testing::IdlearnProgramTest {
 protected:
  /// `idlearn run` of `sweep` with `extra` arguments; expects success.
  void Run(const std::vector<std::string>& sweep, const std::vector<std::string>& extra) {
    std::vector<std::string> arguments = {"run"};
    arguments.insert(arguments.end(), sweep.begin(), sweep.end());
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    const Invocation r = Invoke(arguments);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  /// The "run" indices of FOLDER/summary.json's records.
  static std::vector<std::size_t> RunIndices(const fs::path& folder) {
    std::vector<std::size_t> indices;
    const nlohmann::json summary = nlohmann::json::parse(ReadFile(folder / "summary.json"));
    for (const auto& run : summary.at("runs")) {
      indices.push_back(run.at("run").get<std::size_t>());
    }
    return indices;
  }
  /// The names of FOLDER's CSV logs.
  static std::set<std::string> CsvLogs(const fs::path& folder) {
    std::set<std::string> names;
    for (const std::string& name : Entries(folder)) {
      if (name.size() > 4 && name.substr(name.size() - 4) == ".csv") names.insert(name);
    }
    return names;
  }
  /// Runs the three shards of kPlanarSweep into their default folders out/planar_single/shard-K-of-3.
  void RunPlanarShards() {
    for (const char* shard : {"1/3", "2/3", "3/3"}) Run(kPlanarSweep, {"--shard", shard});
  }
  fs::path PlanarShard(int k) const {
    return scratch_ / "out" / "planar_single" / ("shard-" + std::to_string(k) + "-of-3");
  }
  /// `idlearn merge` of `folders` into scratch/merged; expects exit code 2, an error containing each of
  /// `expected` and no output folder.
  void ExpectMergeRefused(const std::vector<fs::path>& folders, const std::vector<std::string>& expected) {
    std::vector<std::string> arguments = {"merge", "--out", (scratch_ / "merged").string()};
    for (const fs::path& folder : folders) arguments.push_back(folder.string());
    const Invocation r = Invoke(arguments);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    for (const std::string& text : expected) EXPECT_NE(r.err.find(text), std::string::npos) << text << " in: " << r.err;
    EXPECT_FALSE(fs::exists(scratch_ / "merged"));
  }
};

TEST_F(ShardedSweepTest, PlanarShardsHoldEachRunOnceAndMergeToTheUnshardedOutput) {
  Run(kPlanarSweep, {"--out", (scratch_ / "whole").string()});
  RunPlanarShards();
  // Round robin, global indices in the records and in the CSV names.
  EXPECT_EQ(RunIndices(PlanarShard(1)), (std::vector<std::size_t>{0, 3}));
  EXPECT_EQ(RunIndices(PlanarShard(2)), (std::vector<std::size_t>{1, 4}));
  EXPECT_EQ(RunIndices(PlanarShard(3)), (std::vector<std::size_t>{2, 5}));
  const std::set<std::string> whole_logs = CsvLogs(scratch_ / "whole");
  ASSERT_EQ(whole_logs.size(), 6u);
  std::set<std::string> shard_logs;
  for (int k = 1; k <= 3; ++k) {
    for (const std::string& name : CsvLogs(PlanarShard(k))) {
      EXPECT_TRUE(shard_logs.insert(name).second) << name << " in two shards";
      EXPECT_EQ(ReadFile(PlanarShard(k) / name), ReadFile(scratch_ / "whole" / name)) << name;
    }
    const nlohmann::json summary = nlohmann::json::parse(ReadFile(PlanarShard(k) / "summary.json"));
    EXPECT_EQ(summary.at("shard"), (nlohmann::json{{"index", k}, {"count", 3}}));
    EXPECT_EQ(summary.at("sweep").at("runs"), 6);
  }
  EXPECT_EQ(shard_logs, whole_logs);
  EXPECT_NE(CsvLogs(PlanarShard(2)).count("run0004_GP_CONST_lr0.1_noise0.0001_seed2.csv"), 0u)
      << ::testing::PrintToString(CsvLogs(PlanarShard(2)));

  // Shards in any order; default output folder out/<scenario name>.
  const Invocation merge = Invoke({"merge", PlanarShard(3).string(), PlanarShard(1).string(), PlanarShard(2).string()});
  ASSERT_EQ(merge.exit_code, 0) << merge.err;
  const fs::path merged = scratch_ / "out" / "planar_single";
  EXPECT_NE(merge.out.find("Merged 3 shards (6 runs)"), std::string::npos) << merge.out;
  EXPECT_NE(merge.out.find("## Table I"), std::string::npos) << merge.out;
  EXPECT_EQ(SummaryWithoutWallTimes(merged).dump(2), SummaryWithoutWallTimes(scratch_ / "whole").dump(2));
  EXPECT_EQ(ReadFile(merged / "table.md"), ReadFile(scratch_ / "whole" / "table.md"));
  EXPECT_FALSE(nlohmann::json::parse(ReadFile(merged / "summary.json")).contains("shard"));
  EXPECT_EQ(CsvLogs(merged), whole_logs);
}

TEST_F(ShardedSweepTest, KukaShardsMergeToTheUnshardedOutput) {
  const std::vector<std::string> sweep = {"kuka_single",
                                          "--set",
                                          "duration_sec=0.05",
                                          "--set",
                                          "sweep.policy=[1,2]",
                                          "--set",
                                          "sweep.variant=[CONST, GP+CONST]",
                                          "--quiet"};
  Run(sweep, {"--out", (scratch_ / "whole").string()});
  std::vector<std::string> merge = {"merge", "--out", (scratch_ / "merged").string()};
  for (const char* shard : {"1/3", "2/3", "3/3"}) {  // 4 runs: 2, 1, 1
    const fs::path folder = scratch_ / ("shard" + std::string(shard).substr(0, 1));
    Run(sweep, {"--shard", shard, "--out", folder.string()});
    merge.push_back(folder.string());
  }
  EXPECT_EQ(RunIndices(scratch_ / "shard1"), (std::vector<std::size_t>{0, 3}));
  EXPECT_EQ(RunIndices(scratch_ / "shard3"), (std::vector<std::size_t>{2}));
  const Invocation r = Invoke(merge);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(SummaryWithoutWallTimes(scratch_ / "merged").dump(2), SummaryWithoutWallTimes(scratch_ / "whole").dump(2));
  EXPECT_EQ(TableWithoutWallTimes(scratch_ / "merged"), TableWithoutWallTimes(scratch_ / "whole"));
  EXPECT_NE(TableWithoutWallTimes(scratch_ / "merged"), ReadFile(scratch_ / "merged" / "table.md"))
      << "the real-time factor column is removed";
}

TEST_F(ShardedSweepTest, BadShardIsAUsageErrorNamingTheOptionAndTheRangeAndWritesNothing) {
  const std::vector<std::pair<std::string, std::string>> cases = {{"0/3", "[1, 3]"},
                                                                  {"4/3", "[1, 3]"},
                                                                  {"x", "1 <= K <= N"},
                                                                  {"2/0", "N must be at least 1"},
                                                                  {"1/7", "N in [1, 6]"}};  // the sweep has 6 runs
  for (const auto& [shard, range] : cases) {
    std::vector<std::string> arguments = {"run"};
    arguments.insert(arguments.end(), kPlanarSweep.begin(), kPlanarSweep.end());
    arguments.insert(arguments.end(), {"--shard", shard});
    const Invocation r = Invoke(arguments);
    EXPECT_EQ(r.exit_code, 2) << shard << ": " << r.err;
    EXPECT_NE(r.err.find("--shard"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(range), std::string::npos) << shard << ": " << r.err;
    EXPECT_EQ(Entries(scratch_), (std::set<std::string>{})) << shard;
  }
  const Invocation fit = Invoke({"run", "kuka_fit", "--shard", "1/2"});
  EXPECT_EQ(fit.exit_code, 2) << fit.err;
  EXPECT_NE(fit.err.find("--shard 1/2"), std::string::npos) << fit.err;
  EXPECT_EQ(Entries(scratch_), (std::set<std::string>{}));
}

TEST_F(ShardedSweepTest, MergeRefusesMissingRepeatedForeignAndOverlappingShards) {
  RunPlanarShards();
  ExpectMergeRefused({PlanarShard(1), PlanarShard(2)}, {"shard 3/3 is missing"});
  ExpectMergeRefused({PlanarShard(1), PlanarShard(2), PlanarShard(3), PlanarShard(1)},
                     {"shard-1-of-3 and ", "are both shard 1/3"});
  ExpectMergeRefused({scratch_ / "nothing"}, {"nothing: no readable summary.json"});
  ExpectMergeRefused({}, {"folders is required"});

  // A shard of another sweep (another duration), and one of another split.
  const fs::path other = scratch_ / "other";
  std::vector<std::string> shorter = kPlanarSweep;
  std::replace(shorter.begin(), shorter.end(), std::string("duration_sec=0.2"), std::string("duration_sec=0.1"));
  ASSERT_NE(shorter, kPlanarSweep);
  Run(shorter, {"--shard", "3/3", "--out", other.string()});
  ExpectMergeRefused({PlanarShard(1), PlanarShard(2), other},
                     {other.string() + ": not a shard of the same sweep as", "'config.duration_sec'"});
  const fs::path halves = scratch_ / "halves";
  Run(kPlanarSweep, {"--shard", "2/2", "--out", halves.string()});
  ExpectMergeRefused({PlanarShard(1), halves}, {halves.string() + ": shard 2/2 of a sweep split into 2 shards"});

  // An unsharded run's folder is no shard.
  const fs::path whole = scratch_ / "whole";
  Run(kPlanarSweep, {"--out", whole.string()});
  ExpectMergeRefused({whole}, {whole.string() + "/summary.json: not the summary of a shard"});

  // Overlapping runs: shard 2 also claims run 0; and shard 3 lost its run 5.
  const fs::path doctored = scratch_ / "doctored";
  fs::copy(PlanarShard(2), doctored);
  nlohmann::ordered_json summary = nlohmann::ordered_json::parse(ReadFile(doctored / "summary.json"));
  nlohmann::ordered_json first = nlohmann::ordered_json::parse(ReadFile(PlanarShard(1) / "summary.json"));
  summary["runs"].push_back(first["runs"][0]);
  std::ofstream(doctored / "summary.json") << summary.dump(2);
  ExpectMergeRefused({PlanarShard(1), doctored, PlanarShard(3)}, {"run 0 is also in", "overlapping"});
  summary["runs"].erase(summary["runs"].size() - 1);
  summary["runs"].erase(summary["runs"].size() - 1);
  std::ofstream(doctored / "summary.json") << summary.dump(2);
  ExpectMergeRefused({PlanarShard(1), doctored, PlanarShard(3)}, {"run 4 of shard 2/3 is missing"});

  // Nothing above wrote the merged folder; the valid set still merges.
  const Invocation ok = Invoke({"merge", "--out", (scratch_ / "merged").string(), PlanarShard(1).string(),
                                PlanarShard(2).string(), PlanarShard(3).string()});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  // --out must not be a shard's folder.
  const Invocation onto = Invoke({"merge", "--out", PlanarShard(1).string(), PlanarShard(1).string(),
                                  PlanarShard(2).string(), PlanarShard(3).string()});
  EXPECT_EQ(onto.exit_code, 2) << onto.err;
  EXPECT_NE(onto.err.find("is the shard folder"), std::string::npos) << onto.err;
}

TEST_F(ShardedSweepTest, HelpOfRunAndMergeDescribesSharding) {
  const Invocation run = Invoke({"run", "--help"});
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_NE(run.out.find("--shard"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("i mod N = K - 1"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("shard-K-of-N"), std::string::npos) << run.out;
  const Invocation merge = Invoke({"merge", "--help"});
  EXPECT_EQ(merge.exit_code, 0);
  EXPECT_NE(merge.out.find("--out"), std::string::npos) << merge.out;
  EXPECT_NE(merge.out.find("wall_seconds"), std::string::npos) << merge.out;
}

}  // namespace
}  // namespace idlearn
