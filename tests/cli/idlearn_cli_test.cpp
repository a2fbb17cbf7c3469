// End-to-end tests of the `idlearn` command-line program (diagrams/idlearn_main.cpp), run as a child process.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "diagrams/cli/embedded_scenarios.h"
#include "tests/cli/idlearn_program_fixture.h"

namespace idlearn {
namespace {

namespace fs = std::filesystem;
using testing::Invocation;
using testing::ReadFile;
using CliTest = testing::IdlearnProgramTest;

TEST_F(CliTest, OutOfRangeOverrideIsAUsageErrorAndWritesNothing) {
  const fs::path out = scratch_ / "out";
  fs::create_directories(out);
  const Invocation r = Invoke({"run", "planar_table1", "--set", "gp.window_size=1", "--out", out.string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("gp.window_size"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[2, 1000]"), std::string::npos) << r.err;
  EXPECT_TRUE(Entries(out).empty());
  // Without --out, the default directory (out/<scenario>) is not created either.
  const Invocation default_out = Invoke({"run", "planar_table1", "--set", "gp.window_size=1"});
  EXPECT_EQ(default_out.exit_code, 2) << default_out.err;
  EXPECT_EQ(Entries(scratch_), (std::set<std::string>{"out"}));
  EXPECT_TRUE(Entries(out).empty());
}

TEST_F(CliTest, ADurationShorterThanOneControlPeriodIsAUsageErrorNamingTheKey) {
  const Invocation r = Invoke({"run", "planar_single", "--set", "duration_sec=0.004"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("key 'duration_sec' (0.004) must be at least one control period (control_period_sec = 0.01)"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(Entries(scratch_).empty());
}

TEST_F(CliTest, TheDefaultOutputFolderStaysInOutWhateverTheName) {
  const Invocation r =
      Invoke({"run", "planar_single", "--set", "duration_sec=0.05", "--set", "name=../escaped", "--quiet"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Entries(scratch_), (std::set<std::string>{"out"}));
  EXPECT_EQ(Entries(scratch_ / "out"), (std::set<std::string>{"___escaped"}));
  EXPECT_TRUE(fs::exists(scratch_ / "out" / "___escaped" / "summary.json"));
}

TEST_F(CliTest, ConfigsThatAreNotOneSmallYamlFileAreUsageErrorsNamingTheFile) {
  const fs::path folder = scratch_ / "a_folder";
  fs::create_directories(folder);
  const fs::path empty = scratch_ / "empty.yaml";
  std::ofstream(empty) << "  \n\n";
  const fs::path two = scratch_ / "two.yaml";
  std::ofstream(two) << "scenario: planar\nseed: 1\n---\nlearning_rate: .nan\n";
  const fs::path big = scratch_ / "big.yaml";
  {
    std::ofstream stream(big);
    stream << "scenario: planar\n";
    for (int i = 0; i < 70000; ++i) stream << "# padding line " << i << "\n";
  }
  const std::vector<std::pair<std::string, std::string>> cases = {
      {folder.string(), "is a directory"},
      {"/dev/zero", "not a regular file"},
      {empty.string(), "is empty"},
      {two.string(), "holds 2 YAML documents"},
      {big.string(), "a scenario file may have at most 1048576 bytes"},
  };
  for (const auto& [config, expected] : cases) {
    const Invocation r = Invoke({"run", config, "--out", (scratch_ / "out").string()});
    EXPECT_EQ(r.exit_code, 2) << config << ": " << r.err;
    EXPECT_NE(r.err.find(config), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(scratch_ / "out")) << config;
  }
}

TEST_F(CliTest, UnknownKeyIsAUsageErrorListingTheValidKeys) {
  const Invocation r = Invoke({"run", "planar_table1", "--set", "nosuchkey=1", "--out", (scratch_ / "out").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("nosuchkey"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("gp.window_size"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sweep.<key>"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(scratch_ / "out"));
}

TEST_F(CliTest, UnknownScenarioIsAUsageErrorNamingTheProvidedOnes) {
  const Invocation r = Invoke({"run", "no_such_scenario"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("no_such_scenario"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("planar_table1"), std::string::npos) << r.err;
}

TEST_F(CliTest, MissingSubcommandIsAUsageError) {
  EXPECT_EQ(Invoke({}).exit_code, 2);
  EXPECT_EQ(Invoke({"frobnicate"}).exit_code, 2);
  EXPECT_EQ(Invoke({"run", "--threads", "-3"}).exit_code, 2);
}

TEST_F(CliTest, DynamicsPrintsOneJsonObjectAndRefusesBadInputWithExitCode2) {
  const Invocation ok = Invoke({"dynamics", "kuka_lwr4", "--q", "0,0.5,0,-1,0,0.3,0", "--qdd", "1,0,0,0,0,0,0"});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const nlohmann::json result = nlohmann::json::parse(ok.out);
  EXPECT_EQ(result.at("tau").size(), 7u);
  EXPECT_EQ(result.at("mass_matrix").size(), 7u);
  EXPECT_EQ(result.at("gravity").size(), 7u);
  // qdot = 0: tau = M qdd + gravity, so tau - gravity is M's first column.
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(result["tau"][i].get<double>() - result["gravity"][i].get<double>(),
                result["mass_matrix"][i][0].get<double>(), 1e-12);
  }
  const Invocation short_q = Invoke({"dynamics", "kuka_lwr4", "--q", "0,0.5"});
  EXPECT_EQ(short_q.exit_code, 2);
  EXPECT_TRUE(short_q.out.empty()) << short_q.out;
  EXPECT_NE(short_q.err.find("--q has 2 values"), std::string::npos) << short_q.err;
  EXPECT_NE(short_q.err.find("needs 7"), std::string::npos) << short_q.err;
  const Invocation word = Invoke({"dynamics", "kuka_lwr4", "--q", "0,0,0,0,0,0,0", "--qdot", "0,x,0,0,0,0,0"});
  EXPECT_EQ(word.exit_code, 2);
  EXPECT_TRUE(word.out.empty());
  EXPECT_NE(word.err.find("--qdot: 'x'"), std::string::npos) << word.err;
  const Invocation unknown = Invoke({"dynamics", "no_such_robot", "--q", "0"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_TRUE(unknown.out.empty());
  EXPECT_NE(unknown.err.find("no_such_robot"), std::string::npos) << unknown.err;
  EXPECT_EQ(Invoke({"dynamics", "kuka_lwr4"}).exit_code, 2);  // --q is required
}

TEST_F(CliTest, ListNamesEveryProvidedScenario) {
  const Invocation r = Invoke({"list"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  ASSERT_FALSE(EmbeddedScenarios().empty());
  for (const EmbeddedScenario& s : EmbeddedScenarios()) EXPECT_NE(r.out.find(s.name), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("planar_table1"), std::string::npos) << r.out;
}

TEST_F(CliTest, DotPrintsTheDiagram) {
  const Invocation r = Invoke({"dot", "planar_table1"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("digraph", 0), 0u) << r.out;
  for (const char* block : {"plant", "finite_difference", "policy", "rbd_feedforward", "torque"}) {
    EXPECT_NE(r.out.find(block), std::string::npos) << block;
  }
  const Invocation bad = Invoke({"dot", "planar_table1", "--set", "gp.kappa=0"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("gp.kappa"), std::string::npos) << bad.err;
}

TEST_F(CliTest, RedirectedProgressIsOneLinePerTenPercentWithoutCarriageReturns) {
  const Invocation r =
      Invoke({"run", "planar_single", "--set", "duration_sec=0.2", "--set", "sweep.seed=[1,2,3,4,5,6,7,8,9,10,11,12]",
              "--threads", "2", "--out", (scratch_ / "progress").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
  std::size_t lines = 0;
  for (std::size_t at = r.err.find("runs done"); at != std::string::npos; at = r.err.find("runs done", at + 1)) ++lines;
  EXPECT_EQ(lines, 10u) << r.err;  // 12 runs: one line at each new tenth
  EXPECT_NE(r.err.find("[12/12] runs done (100%)\n"), std::string::npos) << r.err;
}

TEST_F(CliTest, TinyRunWritesASummaryWithEveryRun) {
  const fs::path out = scratch_ / "tiny";
  const Invocation r =
      Invoke({"run", "planar_table1", "--set", "sweep.learning_rate=[0.5]", "--set", "sweep.noise_std=[1e-4]", "--set",
              "sweep.seed=[1]", "--set", "duration_sec=0.5", "--threads", "1", "--quiet", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Only the two reports (written atomically: no temporary files left behind).
  EXPECT_EQ(Entries(out), (std::set<std::string>{"summary.json", "table.md"}));
  nlohmann::json summary;
  ASSERT_NO_THROW(summary = nlohmann::json::parse(ReadFile(out / "summary.json")));
  EXPECT_EQ(summary.at("scenario"), "planar_table1");
  const nlohmann::json& runs = summary.at("runs");
  ASSERT_TRUE(runs.is_array());
  ASSERT_EQ(runs.size(), 2u);  // the file's sweep.variant: CONST and GP+CONST
  std::set<std::string> variants;
  for (const nlohmann::json& run : runs) {
    for (const char* field : {"variant", "learning_rate", "noise_std", "seed", "tracking_error_position",
                              "mean_abs_offset", "mean_abs_gp_feedforward", "rejected_samples", "wall_seconds"}) {
      EXPECT_TRUE(run.contains(field)) << field << " missing in " << run.dump();
    }
    variants.insert(run.at("variant").get<std::string>());
    EXPECT_EQ(run.at("learning_rate").get<double>(), 0.5);
    EXPECT_EQ(run.at("noise_std").get<double>(), 1e-4);
    EXPECT_EQ(run.at("seed").get<int>(), 1);
    EXPECT_EQ(run.at("ticks").get<int>(), 50);  // 0.5 s at 100 Hz
    const double error = run.at("tracking_error_position").get<double>();
    EXPECT_TRUE(std::isfinite(error) && error >= 0.0) << error;
    EXPECT_GT(run.at("mean_abs_offset").get<double>(), 0.0);  // both variants adapt w
    EXPECT_EQ(run.at("rejected_samples").get<int>(), 0);
    EXPECT_GT(run.at("wall_seconds").get<double>(), 0.0);
    if (run.at("variant") == "CONST") {
      EXPECT_EQ(run.at("mean_abs_gp_feedforward").get<double>(), 0.0);
    }
  }
  EXPECT_EQ(variants, (std::set<std::string>{"CONST", "GP+CONST"}));
  // The report's configuration shows the override.
  EXPECT_EQ(summary.at("config").at("duration_sec"), "0.5");
  EXPECT_NE(r.out.find("planar_table1"), std::string::npos);
}

}  // namespace
}  // namespace idlearn

namespace idlearn {
namespace {

TEST_F(CliTest, KukaTrajectoryWritesTheRunsPerTickLogAndPerJointMetrics) {
  const fs::path out = scratch_ / "kuka_trajectory";
  const Invocation r =
      Invoke({"run", "kuka_trajectory", "--set", "duration_sec=0.05", "--quiet", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string log_name = "run0000_policy1_GP_CONST_lr0.01_seed1.csv";
  EXPECT_EQ(Entries(out), (std::set<std::string>{log_name, "summary.json", "table.md"}));
  const std::string log = ReadFile(out / log_name);
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1 + 51);  // header, ticks 0..50
  EXPECT_EQ(log.rfind("time_sec,q[0],", 0), 0u) << log.substr(0, 80);
  const nlohmann::json run = nlohmann::json::parse(ReadFile(out / "summary.json")).at("runs").at(0);
  EXPECT_EQ(run.at("tracking_error_acceleration_per_joint").size(), 7u);
  EXPECT_EQ(run.at("mean_abs_gp_feedforward_per_joint").size(), 7u);
  EXPECT_EQ(nlohmann::json::parse(ReadFile(out / "summary.json")).at("config").at("model.urdf"), "kuka_lwr4_fitted");
}

TEST_F(CliTest, ARunThatDoesNotFinishInsideASweepIsNamedByItsSweptValuesAndTheOtherIsKept) {
  // eta = 100 makes the offset diverge within milliseconds.
  const fs::path out = scratch_ / "failing";
  const Invocation r = Invoke({"run", "kuka_single", "--set", "duration_sec=0.05", "--set", "variant=CONST", "--set",
                               "sweep.learning_rate=[0.01,100]", "--threads", "1", "--quiet", "--out", out.string()});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("run 1 (learning_rate=100) "), std::string::npos) << r.err;
  const nlohmann::json runs = nlohmann::json::parse(ReadFile(out / "summary.json")).at("runs");
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].at("status"), "ok");
  EXPECT_NE(runs[1].at("status"), "ok");
}

TEST_F(CliTest, KukaRunWritesTablesAndEverySweptKey) {
  const fs::path out = scratch_ / "kuka";
  const Invocation r = Invoke({"run", "kuka_single", "--set", "duration_sec=0.05", "--set", "sweep.policy=[2,3]",
                               "--set", "plant.payload.mass_kg=0.5", "--set", "plant.payload.com_m=[0,0,0.04]",
                               "--quiet", "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Entries(out), (std::set<std::string>{"summary.json", "table.md"}));
  EXPECT_NE(r.out.find("Table II"), std::string::npos);
  EXPECT_NE(r.out.find("Table III"), std::string::npos);
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(out / "summary.json"));
  EXPECT_EQ(summary.at("swept_keys"), nlohmann::json::array({"policy"}));
  EXPECT_EQ(summary.at("config").at("plant.payload.com_m"), "[0, 0, 0.04]");
  const nlohmann::json& runs = summary.at("runs");
  ASSERT_EQ(runs.size(), 2u);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(runs[i].at("policy").get<int>(), static_cast<int>(i) + 2);
    for (const char* field : {"tracking_error_acceleration", "mean_abs_offset", "policy_switches", "timeouts",
                              "joint_limit_violations", "real_time_factor", "ticks"}) {
      EXPECT_TRUE(runs[i].contains(field)) << field;
    }
    EXPECT_EQ(runs[i].at("ticks").get<int>(), 50);  // 0.05 s at 1 kHz
  }
  // Bad KUKA keys: usage error naming the key and range, nothing written.
  const Invocation bad = Invoke({"run", "kuka_single", "--set", "policy=5", "--out", (scratch_ / "bad").string()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("'policy'"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("integer in [1, 4]"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(scratch_ / "bad"));
  const Invocation dot = Invoke({"dot", "kuka_single"});
  ASSERT_EQ(dot.exit_code, 0) << dot.err;
  for (const char* block : {"policy", "arm", "rbd_feedforward", "offset", "gp", "torque_noise", "acceleration_noise"}) {
    EXPECT_NE(dot.out.find(block), std::string::npos) << block;
  }
}

}  // namespace
}  // namespace idlearn
