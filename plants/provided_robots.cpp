#include "plants/provided_robots.h"

#include <filesystem>
#include <stdexcept>

#include "plants/kuka_lwr4_model.h"
#include "plants/urdf_chain_reader.h"

namespace idlearn {

const std::vector<std::string>& ProvidedRobotNames() {
  static const std::vector<std::string> names{"kuka_lwr4", "kuka_lwr4_fitted"};
  return names;
}

RigidBodyChain LoadRobotChain(const std::string& name_or_path) {
  if (name_or_path == "kuka_lwr4") return KukaLwr4Chain();
  if (name_or_path == "kuka_lwr4_fitted") return KukaLwr4FittedChain();
  if (!std::filesystem::is_regular_file(name_or_path)) {
    std::string names;
    for (const std::string& name : ProvidedRobotNames()) names += (names.empty() ? "" : ", ") + name;
    throw std::invalid_argument("robot '" + name_or_path + "' is neither a provided robot (" + names +
                                ") nor a readable URDF file");
  }
  return ReadUrdfChainFile(name_or_path);
}

RigidBodyChain WithLinkInertials(const RigidBodyChain& robot, const RigidBodyChain& params,
                                 const std::string& params_source) {
  if (params.num_joints() != robot.num_joints()) {
    throw std::invalid_argument("'" + params_source + "' has " + std::to_string(params.num_joints()) +
                                " moving joints, robot '" + robot.name + "' has " + std::to_string(robot.num_joints()));
  }
  RigidBodyChain result = robot;
  for (int i = 0; i < robot.num_joints(); ++i) {
    if (params.joints[i].name != robot.joints[i].name) {
      throw std::invalid_argument("'" + params_source + "': moving joint " + std::to_string(i + 1) + " is '" +
                                  params.joints[i].name + "', robot '" + robot.name + "' has '" + robot.joints[i].name +
                                  "' there");
    }
    result.joints[i].link = params.joints[i].link;
  }
  return result;
}

}  // namespace idlearn
