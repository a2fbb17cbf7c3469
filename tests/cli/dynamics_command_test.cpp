// RunDynamicsCommand: the JSON of `idlearn dynamics` against the library, and its input errors.
#include "diagrams/cli/dynamics_command.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Core>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "plants/chain_inverse_dynamics_model.h"
#include "plants/kuka_lwr4_model.h"

namespace idlearn {
namespace {

struct Result {
  int exit_code;
  std::string out, err;
};

Result RunDynamics(const DynamicsRequest& request) {
  std::ostringstream out, err;
  const int code = RunDynamicsCommand(request, out, err);
  return {code, out.str(), err.str()};
}

Eigen::VectorXd ToEigen(const nlohmann::json& array) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(array.size()));
  for (std::size_t i = 0; i < array.size(); ++i) v[static_cast<Eigen::Index>(i)] = array[i].get<double>();
  return v;
}

TEST(DynamicsCommandTest, KukaOutputMatchesTheLibrary) {
  const Result r =
      RunDynamics({"kuka_lwr4", "0.1,0.5,-0.2,-1,0.3,0.3,0.7", "0.2,-0.1,0,0.4,0,0,1", "1,2,3,-1,0,0.5,0"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty());
  const nlohmann::json json = nlohmann::json::parse(r.out);
  Eigen::VectorXd q(7), qdot(7), qdd(7);
  q << 0.1, 0.5, -0.2, -1, 0.3, 0.3, 0.7;
  qdot << 0.2, -0.1, 0, 0.4, 0, 0, 1;
  qdd << 1, 2, 3, -1, 0, 0.5, 0;
  const ChainInverseDynamicsModel model(KukaLwr4Chain());
  EXPECT_LT((ToEigen(json.at("tau")) - model.CalcTorque(q, qdot, qdd)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((ToEigen(json.at("gravity")) - model.CalcGravityTorque(q)).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::MatrixXd mass_matrix = model.CalcMassMatrix(q);
  ASSERT_EQ(json.at("mass_matrix").size(), 7u);
  for (int i = 0; i < 7; ++i) {
    EXPECT_LT((ToEigen(json["mass_matrix"][i]) - mass_matrix.row(i).transpose()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(DynamicsCommandTest, VelocityAndAccelerationDefaultToZero) {
  const Result r = RunDynamics({"kuka_lwr4", "0,0.5,0,-1,0,0.3,0", "", ""});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json json = nlohmann::json::parse(r.out);
  EXPECT_LT((ToEigen(json.at("tau")) - ToEigen(json.at("gravity"))).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(DynamicsCommandTest, ReadsAUrdfPath) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("dynamics_command_test_" + std::to_string(::getpid()) + ".urdf"))
          .string();
  { std::ofstream(path) << KukaLwr4Urdf(); }
  const Result from_file = RunDynamics({path, "0,0.5,0,-1,0,0.3,0", "", ""});
  const Result provided = RunDynamics({"kuka_lwr4", "0,0.5,0,-1,0,0.3,0", "", ""});
  std::remove(path.c_str());
  ASSERT_EQ(from_file.exit_code, 0) << from_file.err;
  EXPECT_EQ(from_file.out, provided.out);
}

TEST(DynamicsCommandTest, ParamsReplaceTheLinkInertialsAndTheFittedModelIsProvided) {
  // --params with the fitted model's URDF on the nominal robot gives the provided fitted model's output, which
  // differs from the nominal one's (other masses), and equals the library's fitted chain.
  const std::string path =
      (std::filesystem::temp_directory_path() / ("dynamics_params_test_" + std::to_string(::getpid()) + ".urdf"))
          .string();
  { std::ofstream(path) << KukaLwr4FittedUrdf(); }
  const std::string q = "0.1,0.5,-0.2,-1,0.3,0.3,0.7";
  const Result with_params = RunDynamics({"kuka_lwr4", q, "0.2,0,0,0,0,0,1", "1,0,0,0,0,0,0", path});
  const Result fitted = RunDynamics({"kuka_lwr4_fitted", q, "0.2,0,0,0,0,0,1", "1,0,0,0,0,0,0"});
  const Result nominal = RunDynamics({"kuka_lwr4", q, "0.2,0,0,0,0,0,1", "1,0,0,0,0,0,0"});
  std::remove(path.c_str());
  ASSERT_EQ(with_params.exit_code, 0) << with_params.err;
  ASSERT_EQ(fitted.exit_code, 0) << fitted.err;
  EXPECT_EQ(with_params.out, fitted.out);
  EXPECT_NE(fitted.out, nominal.out);
  const ChainInverseDynamicsModel library(KukaLwr4FittedChain());
  Eigen::VectorXd qv(7), qdot = Eigen::VectorXd::Zero(7), qdd = Eigen::VectorXd::Zero(7);
  qv << 0.1, 0.5, -0.2, -1, 0.3, 0.3, 0.7;
  qdot[0] = 0.2;
  qdot[6] = 1.0;
  qdd[0] = 1.0;
  const Eigen::VectorXd expected = library.CalcTorque(qv, qdot, qdd);
  EXPECT_LT((ToEigen(nlohmann::json::parse(fitted.out).at("tau")) - expected).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(DynamicsCommandTest, BadInputIsExitCode2WithNothingOnStdout) {
  struct Case {
    DynamicsRequest request;
    std::string part;
  };
  const Case cases[] = {
      {{"kuka_lwr4", "0,0,0", "", ""}, "--q has 3 values; the robot has 7 joints, so it needs 7"},
      {{"kuka_lwr4", "0,0,0,0,0,0,0", "1,2", ""}, "--qdot has 2 values"},
      {{"kuka_lwr4", "0,0,0,0,0,0,0", "", "0,0,0,0,0,0,0,0"}, "--qdd has 8 values"},
      {{"kuka_lwr4", "0,0,zero,0,0,0,0", "", ""}, "--q: 'zero' (entry 3) is not a finite number"},
      {{"kuka_lwr4", "0,0,0,0,0,0,nan", "", ""}, "--q: 'nan' (entry 7) is not a finite number"},
      {{"kuka_lwr4", "0,0,,0,0,0,0", "", ""}, "--q: '' (entry 3)"},
      {{"puma560", "0", "", ""},
       "robot 'puma560' is neither a provided robot (kuka_lwr4, kuka_lwr4_fitted) nor a readable URDF"},
      {{"kuka_lwr4", "0,0,0,0,0,0,0", "", "", "no_such_params.urdf"},
       "--params 'no_such_params.urdf' is not a readable"},
  };
  for (const Case& c : cases) {
    const Result r = RunDynamics(c.request);
    EXPECT_EQ(r.exit_code, 2) << c.part;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_NE(r.err.find(c.part), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace idlearn
