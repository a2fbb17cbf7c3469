#include "diagrams/cli/dynamics_command.h"

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "plants/chain_inverse_dynamics_model.h"
#include "plants/provided_robots.h"
#include "plants/urdf_chain_reader.h"

namespace idlearn {
namespace {

constexpr int kExitUsageError = 2;

/// Parses "a,b,c" into `count` finite numbers; an empty text is `count` zeros. Throws
/// std::invalid_argument naming `option`.
Eigen::VectorXd ParseVector(const std::string& text, const std::string& option, int count) {
  if (text.empty()) return Eigen::VectorXd::Zero(count);
  std::vector<double> values;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = text.find(',', begin);
    const std::string item = text.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    const std::size_t first = item.find_first_not_of(" \t");
    const std::size_t last = item.find_last_not_of(" \t");
    const std::string trimmed = first == std::string::npos ? "" : item.substr(first, last - first + 1);
    char* parsed_end = nullptr;
    errno = 0;
    const double value = trimmed.empty() ? 0.0 : std::strtod(trimmed.c_str(), &parsed_end);
    if (trimmed.empty() || parsed_end != trimmed.c_str() + trimmed.size() || errno == ERANGE || !std::isfinite(value)) {
      throw std::invalid_argument(option + ": '" + trimmed + "' (entry " + std::to_string(values.size() + 1) +
                                  ") is not a finite number; give " + std::to_string(count) +
                                  " comma-separated numbers");
    }
    values.push_back(value);
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  if (static_cast<int>(values.size()) != count) {
    throw std::invalid_argument(option + " has " + std::to_string(values.size()) + " values; the robot has " +
                                std::to_string(count) + " joints, so it needs " + std::to_string(count));
  }
  return Eigen::Map<const Eigen::VectorXd>(values.data(), count);
}

/// "kuka_lwr4, kuka_lwr4_fitted"
std::string ProvidedRobotList() {
  std::string names;
  for (const std::string& name : ProvidedRobotNames()) names += (names.empty() ? "" : ", ") + name;
  return names;
}

RigidBodyChain LoadRobot(const DynamicsRequest& request) {
  const RigidBodyChain robot = LoadRobotChain(request.robot);
  if (request.params.empty()) return robot;
  if (!std::filesystem::is_regular_file(request.params)) {
    throw std::invalid_argument("--params '" + request.params + "' is not a readable file");
  }
  return WithLinkInertials(robot, ReadUrdfChainFile(request.params), request.params);
}

std::vector<double> ToStd(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

}  // namespace

CLI::App* AddDynamicsCommand(CLI::App& app, DynamicsRequest& request) {
  CLI::App* command = app.add_subcommand(
      "dynamics",
      "Print the rigid-body model of a robot at one state as JSON: tau = M(q) qdd + h(q, qdot), M(q), and the "
      "gravity torque holding the arm at q (gravity 9.81 m/s^2 along the base's -z, no friction)");
  command->add_option("robot", request.robot, "Provided robot (" + ProvidedRobotList() + ") or a URDF path")
      ->required();
  command->add_option("--q", request.q, "Joint positions, comma-separated (rad or m), one per joint")->required();
  command->add_option("--qdot", request.qdot, "Joint velocities, comma-separated (rad/s or m/s; default 0)");
  command->add_option("--qdd", request.qdd, "Joint accelerations, comma-separated (rad/s^2 or m/s^2; default 0)");
  command->add_option("--params", request.params,
                      "URDF whose link inertials (mass, COM, inertia) replace the robot's, e.g. the fitted_model.urdf "
                      "of fit-rbd (same joints)");
  return command;
}

int RunDynamicsCommand(const DynamicsRequest& request, std::ostream& out, std::ostream& err) {
  nlohmann::ordered_json result;  // keys in the documented order
  try {
    const ChainInverseDynamicsModel model(LoadRobot(request));
    const int n = model.num_joints();
    const Eigen::VectorXd q = ParseVector(request.q, "--q", n);
    const Eigen::VectorXd qdot = ParseVector(request.qdot, "--qdot", n);
    const Eigen::VectorXd qdd = ParseVector(request.qdd, "--qdd", n);
    const Eigen::MatrixXd mass_matrix = model.CalcMassMatrix(q);
    result["tau"] = ToStd(model.CalcTorque(q, qdot, qdd));
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    for (int i = 0; i < n; ++i) rows.push_back(ToStd(mass_matrix.row(i).transpose()));
    result["mass_matrix"] = rows;
    result["gravity"] = ToStd(model.CalcGravityTorque(q));
  } catch (const std::invalid_argument& e) {
    err << "idlearn: error: dynamics: " << e.what() << "\n";
    return kExitUsageError;
  }
  out << result.dump() << "\n";
  return 0;
}

}  // namespace idlearn
