#pragma once
/// @file
/// Robots by name: the descriptions compiled into the library, or a URDF file.

#include <string>
#include <vector>

#include "solvers/rigid_body_chain.h"

namespace idlearn {

/// The names of the robots compiled into the library: "kuka_lwr4" (KukaLwr4Chain(), the simulated arm's rigid
/// body) and "kuka_lwr4_fitted" (KukaLwr4FittedChain(), the KUKA study's fitted baseline model).
const std::vector<std::string>& ProvidedRobotNames();

/// The chain of the provided robot `name_or_path`, or else of the URDF file at that path. Throws
/// std::invalid_argument naming it and the provided robots if it is neither, or the URDF reader's error.
RigidBodyChain LoadRobotChain(const std::string& name_or_path);

/// `robot` with the link inertials (mass, COM, inertia) of `params`, e.g. a fitted_model.urdf of
/// `idlearn fit-rbd`; kinematics and limits stay `robot`'s. Throws std::invalid_argument naming `params_source`
/// if the joint counts or joint names differ.
RigidBodyChain WithLinkInertials(const RigidBodyChain& robot, const RigidBodyChain& params,
                                 const std::string& params_source);

}  // namespace idlearn
