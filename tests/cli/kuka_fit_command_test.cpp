// End-to-end tests of `idlearn fit-rbd` and `idlearn run kuka_fit`, and of a fitted model in the KUKA study.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "plants/urdf_chain_reader.h"
#include "tests/cli/idlearn_program_fixture.h"

namespace idlearn {
namespace {

namespace fs = std::filesystem;
using testing::Invocation;
using testing::ReadFile;
using KukaFitCliTest = testing::IdlearnProgramTest;

TEST_F(KukaFitCliTest, FitRbdWritesTheFittedModelAndTheKukaStudyRunsWithIt) {
  const fs::path out = scratch_ / "fit";
  const Invocation fit = Invoke({"fit-rbd", "kuka_fit", "--set", "duration_sec=2", "--out", out.string()});
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  EXPECT_NE(fit.out.find("held-out RMSE fitted"), std::string::npos) << fit.out;
  EXPECT_NE(fit.out.find("iterations:"), std::string::npos) << fit.out;
  const RigidBodyChain model = ReadUrdfChainFile((out / "fitted_model.urdf").string());
  EXPECT_EQ(model.num_joints(), 7);
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(out / "fit_summary.json"));
  EXPECT_EQ(summary.at("scenario"), "kuka_fit");
  ASSERT_EQ(summary.at("held_out_rmse_nm").size(), 7u);
  EXPECT_EQ(summary.at("num_samples"), 1999);
  double fitted = 0.0, start = 0.0;  // sums of squares over the joints
  for (int j = 0; j < 7; ++j) {
    fitted += std::pow(summary.at("held_out_rmse_nm")[j].get<double>(), 2);
    start += std::pow(summary.at("start_held_out_rmse_nm")[j].get<double>(), 2);
  }
  EXPECT_LT(fitted, start);
  EXPECT_EQ(summary.at("links")[0].at("mass_kg").get<double>(), model.joints[0].link.mass_kg);

  const fs::path study = scratch_ / "study";
  const Invocation run = Invoke({"run", "kuka_single", "--set", "model.urdf=" + (out / "fitted_model.urdf").string(),
                                 "--set", "duration_sec=0.05", "--quiet", "--out", study.string()});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(fs::exists(study / "summary.json"));
  EXPECT_NE(ReadFile(study / "summary.json").find("fitted_model.urdf"), std::string::npos);
}

TEST_F(KukaFitCliTest, ErrorsWriteNothing) {
  const fs::path out = scratch_ / "bad";
  const Invocation bad_key = Invoke({"fit-rbd", "kuka_fit", "--set", "fit.nope=1", "--out", out.string()});
  EXPECT_EQ(bad_key.exit_code, 2);
  EXPECT_NE(bad_key.err.find("unknown key 'fit.nope'"), std::string::npos) << bad_key.err;
  const Invocation bad_value =
      Invoke({"fit-rbd", "kuka_fit", "--set", "fit.held_out_fraction=1", "--out", out.string()});
  EXPECT_EQ(bad_value.exit_code, 2);
  EXPECT_NE(bad_value.err.find("fit.held_out_fraction"), std::string::npos) << bad_value.err;
  const Invocation other_kind = Invoke({"fit-rbd", "kuka_single", "--out", out.string()});
  EXPECT_EQ(other_kind.exit_code, 2);
  EXPECT_NE(other_kind.err.find("fit-rbd runs kuka_fit scenarios"), std::string::npos) << other_kind.err;
  // A noise level that would overflow the samples is refused at load (the fit's own rejection of
  // non-finite samples: KukaExcitationExperimentTest).
  const Invocation overflowing = Invoke({"fit-rbd", "kuka_fit", "--set", "duration_sec=0.1", "--set",
                                         "noise.acceleration_relative_std=1e308", "--out", out.string()});
  EXPECT_EQ(overflowing.exit_code, 2);
  EXPECT_NE(overflowing.err.find("noise.acceleration_relative_std"), std::string::npos) << overflowing.err;
  EXPECT_NE(overflowing.err.find("[0, 10]"), std::string::npos) << overflowing.err;
  EXPECT_FALSE(fs::exists(out));

  const Invocation missing = Invoke(
      {"run", "kuka_single", "--set", "model.urdf=nowhere.urdf", "--set", "duration_sec=0.05", "--out", out.string()});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("key 'model.urdf'"), std::string::npos) << missing.err;
  EXPECT_NE(missing.err.find("nowhere.urdf"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(KukaFitCliTest, RunAcceptsAKukaFitDocumentAndDotDrawsIt) {
  const Invocation dot = Invoke({"dot", "kuka_fit"});
  EXPECT_EQ(dot.exit_code, 0) << dot.err;
  EXPECT_NE(dot.out.find("excitation"), std::string::npos);
  const Invocation run = Invoke({"run", "kuka_fit", "--set", "duration_sec=0.5", "--out", (scratch_ / "r").string()});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(fs::exists(scratch_ / "r" / "fitted_model.urdf"));
}

}  // namespace
}  // namespace idlearn
