#pragma once
/// @file
/// `idlearn dynamics ROBOT --q ... [--qdot ...] [--qdd ...]`: the rigid-body model of a robot at one state.

#include <iosfwd>
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace idlearn {

/// The command line of `idlearn dynamics`, as given (the joint vectors as comma-separated text).
struct DynamicsRequest {
  std::string robot;   ///< a provided robot (ProvidedRobotNames()) or the path of a URDF file
  std::string q;       ///< joint positions, rad or m, e.g. "0,0.5,0,-1,0,0.3,0"
  std::string qdot;    ///< joint velocities, rad/s or m/s (empty: zero)
  std::string qdd;     ///< joint accelerations, rad/s^2 or m/s^2 (empty: zero)
  std::string params;  ///< URDF whose link inertials replace the robot's (empty: none)
};

/// Adds the `dynamics` subcommand to `app`, filling `request` when parsed; returns the subcommand.
CLI::App* AddDynamicsCommand(CLI::App& app, DynamicsRequest& request);

/// Runs the command: writes ONE JSON object {"tau": [n], "mass_matrix": [[n] x n], "gravity": [n]} and a
/// newline to `out`, with tau = M(q) qdd + h(q, qdot), "gravity" the torque holding the arm still at q
/// (N m or N), from the robot's rigid-body model (ChainInverseDynamicsModel, gravity 9.81 m/s^2 along the
/// base's -z, no friction). Returns 0, or 2 after writing "idlearn: error: ..." to `err` (and nothing to
/// `out`) for an unknown robot or unreadable/unsupported URDF, a vector with the wrong count (naming
/// the option and the expected count) or an entry that is not a finite number (naming the option).
int RunDynamicsCommand(const DynamicsRequest& request, std::ostream& out, std::ostream& err);

}  // namespace idlearn
