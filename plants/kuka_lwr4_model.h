#pragma once
/// @file
/// The provided KUKA LWR 4+ description (plants/models/kuka_lwr4.urdf, compiled into the library).

#include <string>
#include <vector>

#include "plants/joint_friction.h"
#include "solvers/rigid_body_chain.h"

namespace idlearn {

/// The URDF text of the KUKA LWR 4+ (7 revolute joints, base fixed; values and sources in
/// docs/kuka_lwr4_model.md). Also installed as share/idlearn/models/kuka_lwr4.urdf.
const std::string& KukaLwr4Urdf();

/// KukaLwr4Urdf() read by ReadUrdfChain (source "kuka_lwr4"): 7 joints, gravity -9.81 m/s^2 along the
/// base's z. Parsed on each call (about a millisecond): keep the result rather than calling it per tick.
RigidBodyChain KukaLwr4Chain();

/// Friction of the simulated ("true") KUKA arm, per joint 1..7, for ChainPlant::Params::friction (the
/// rigid-body model must not know it): viscous b = 0.674, 0.747, 0.308, 0.842, 0.838, 0.233, 0.193
/// N m s/rad (identified on an LWR4, kjyv/FloBaRoID); Coulomb Fc = 1.0, 1.0, 0.6, 0.6, 0.3, 0.15, 0.1 N m
/// (within the identified 0.04-1.2 N m, larger at the proximal joints); breakaway Fs = 1.6 Fc (stiction
/// excess 0.6 Fc); Stribeck velocity vs = 0.05 rad/s; smoothing v_eps = 0.02 rad/s (the upper end of
/// 0.01-0.02 rad/s, less stiff for the integrator). See docs/kuka_lwr4_model.md.
std::vector<JointFriction::Params> KukaLwr4JointFriction();

}  // namespace idlearn
