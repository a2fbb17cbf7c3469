#include "solvers/rigid_body_regressor.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>

#include "solvers/newton_euler.h"

namespace idlearn {
namespace {

/// Skew-symmetric cross-product matrix: Skew(a) b = a x b.
Eigen::Matrix3d Skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

/// Linear map L with I w = L(w) (I_xx, I_xy, I_xz, I_yy, I_yz, I_zz) for a symmetric I.
Eigen::Matrix<double, 3, 6> InertiaProductMatrix(const Eigen::Vector3d& w) {
  Eigen::Matrix<double, 3, 6> l;
  l << w.x(), w.y(), w.z(), 0.0, 0.0, 0.0,  //
      0.0, w.x(), 0.0, w.y(), w.z(), 0.0,   //
      0.0, 0.0, w.x(), 0.0, w.y(), w.z();
  return l;
}

}  // namespace

LinkInertialParameters InertialParameters(const LinkInertia& link) {
  const double m = link.mass_kg;
  const Eigen::Vector3d& c = link.com_m;
  const Eigen::Matrix3d inertia_origin =
      link.inertia_com + m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  LinkInertialParameters parameters;
  parameters << m, m * c.x(), m * c.y(), m * c.z(), inertia_origin(0, 0), inertia_origin(0, 1), inertia_origin(0, 2),
      inertia_origin(1, 1), inertia_origin(1, 2), inertia_origin(2, 2);
  return parameters;
}

LinkInertia ToLinkInertia(const LinkInertialParameters& parameters) {
  const double m = parameters(0);
  if (!std::isfinite(m) || m <= 0.0) {
    throw std::invalid_argument("ToLinkInertia: the mass must be finite and > 0, got " + std::to_string(m));
  }
  Eigen::Matrix3d inertia_origin;
  inertia_origin << parameters(4), parameters(5), parameters(6),  //
      parameters(5), parameters(7), parameters(8),                //
      parameters(6), parameters(8), parameters(9);
  LinkInertia link;
  link.mass_kg = m;
  link.com_m = parameters.segment<3>(1) / m;
  const Eigen::Vector3d& c = link.com_m;
  link.inertia_com = inertia_origin - m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  return link;
}

Eigen::VectorXd InertialParameterVector(const RigidBodyChain& chain) {
  Eigen::VectorXd parameters(kInertialParametersPerLink * chain.num_joints());
  for (int i = 0; i < chain.num_joints(); ++i) {
    parameters.segment<kInertialParametersPerLink>(kInertialParametersPerLink * i) =
        InertialParameters(chain.joints[i].link);
  }
  return parameters;
}

std::vector<LinkInertia> ToLinkInertias(const Eigen::Ref<const Eigen::VectorXd>& parameters) {
  if (parameters.size() % kInertialParametersPerLink != 0) {
    throw std::invalid_argument("ToLinkInertias: the parameter vector must have 10 entries per link, got " +
                                std::to_string(parameters.size()));
  }
  const int num_links = static_cast<int>(parameters.size() / kInertialParametersPerLink);
  std::vector<LinkInertia> links;
  links.reserve(num_links);
  for (int i = 0; i < num_links; ++i) {
    const LinkInertialParameters link_parameters = parameters.segment<kInertialParametersPerLink>(10 * i);
    if (!std::isfinite(link_parameters(0)) || link_parameters(0) <= 0.0) {
      throw std::invalid_argument("ToLinkInertias: link " + std::to_string(i) +
                                  ": the mass must be finite and > 0, got " + std::to_string(link_parameters(0)));
    }
    links.push_back(ToLinkInertia(link_parameters));
  }
  return links;
}

RigidBodyChain WithInertialParameters(const RigidBodyChain& chain,
                                      const Eigen::Ref<const Eigen::VectorXd>& parameters) {
  if (parameters.size() != kInertialParametersPerLink * chain.num_joints()) {
    throw std::invalid_argument("WithInertialParameters: expected 10 parameters per link (" +
                                std::to_string(kInertialParametersPerLink * chain.num_joints()) + "), got " +
                                std::to_string(parameters.size()));
  }
  const std::vector<LinkInertia> links = ToLinkInertias(parameters);
  RigidBodyChain result = chain;
  for (int i = 0; i < chain.num_joints(); ++i) result.joints[i].link = links[i];
  return result;
}

Eigen::Matrix4d PseudoInertia(const LinkInertia& link) {
  const LinkInertialParameters pi = InertialParameters(link);
  Eigen::Matrix3d inertia_origin;
  inertia_origin << pi(4), pi(5), pi(6), pi(5), pi(7), pi(8), pi(6), pi(8), pi(9);
  Eigen::Matrix4d pseudo_inertia;
  pseudo_inertia.topLeftCorner<3, 3>() = 0.5 * inertia_origin.trace() * Eigen::Matrix3d::Identity() - inertia_origin;
  pseudo_inertia.topRightCorner<3, 1>() = pi.segment<3>(1);
  pseudo_inertia.bottomLeftCorner<1, 3>() = pi.segment<3>(1).transpose();
  pseudo_inertia(3, 3) = pi(0);
  return pseudo_inertia;
}

bool IsPhysicallyConsistent(const LinkInertia& link) {
  if (!std::isfinite(link.mass_kg) || link.mass_kg <= 0.0 || !link.com_m.allFinite() || !link.inertia_com.allFinite()) {
    return false;
  }
  const Eigen::Matrix3d& inertia = link.inertia_com;
  const double scale = inertia.cwiseAbs().maxCoeff();
  if (scale <= 0.0 || (inertia - inertia.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) return false;
  // Sigma_com = 0.5 tr(I_com) E - I_com has eigenvalues (I_b + I_c - I_a) / 2: positive definite exactly when the
  // principal moments are positive and satisfy the strict triangle inequality.
  const Eigen::Matrix3d sigma_com = 0.5 * inertia.trace() * Eigen::Matrix3d::Identity() - inertia;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(sigma_com, Eigen::EigenvaluesOnly);
  return eigen.info() == Eigen::Success && eigen.eigenvalues().minCoeff() > 0.0;
}

void CalcRegressor(const RigidBodyChain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                   const Eigen::Ref<const Eigen::VectorXd>& qdot, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                   Eigen::Ref<Eigen::MatrixXd> regressor) {
  std::vector<LinkMotion> motion;
  PropagateLinkMotion(chain, q, qdot, qdd, motion, "CalcRegressor");
  const int n = chain.num_joints();
  if (regressor.rows() != n || regressor.cols() != kInertialParametersPerLink * n) {
    throw std::invalid_argument("CalcRegressor: the regressor must be " + std::to_string(n) + " x " +
                                std::to_string(kInertialParametersPerLink * n) + ", got " +
                                std::to_string(regressor.rows()) + " x " + std::to_string(regressor.cols()));
  }
  regressor.setZero();
  using BodyRegressor = Eigen::Matrix<double, 6, kInertialParametersPerLink>;  // rows: moment, force
  for (int i = 0; i < n; ++i) {
    const LinkMotion& link = motion[i];
    const Eigen::Vector3d& w = link.angular_velocity;
    const Eigen::Vector3d& alpha = link.angular_acceleration;
    const Eigen::Vector3d& a = link.origin_acceleration;
    // Moment about the link origin N = I_o alpha + w x (I_o w) + h x a and force F = m a + alpha x h + w x (w x h)
    // (h = m c), written as linear maps of (m, h, I_o).
    BodyRegressor body = BodyRegressor::Zero();
    body.block<3, 1>(3, 0) = a;
    body.block<3, 3>(0, 1) = -Skew(a);
    body.block<3, 3>(3, 1) = Skew(alpha) + Skew(w) * Skew(w);
    body.block<3, 6>(0, 4) = InertiaProductMatrix(alpha) + Skew(w) * InertiaProductMatrix(w);
    // Carry the link's wrench down the chain: joint j feels it in frame j; its torque is the axis component.
    for (int j = i; j >= 0; --j) {
      const LinkMotion& joint_link = motion[j];
      regressor.block<1, kInertialParametersPerLink>(j, kInertialParametersPerLink * i) =
          joint_link.revolute ? (joint_link.axis.transpose() * body.topRows<3>()).eval()
                              : (joint_link.axis.transpose() * body.bottomRows<3>()).eval();
      if (j == 0) break;
      const Eigen::Matrix3d& rotation = joint_link.rotation_in_parent;
      const Eigen::Matrix<double, 3, kInertialParametersPerLink> force = rotation * body.bottomRows<3>();
      body.topRows<3>() = rotation * body.topRows<3>() + Skew(joint_link.origin_in_parent) * force;
      body.bottomRows<3>() = force;
    }
  }
}

Eigen::MatrixXd CalcRegressor(const RigidBodyChain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                              const Eigen::Ref<const Eigen::VectorXd>& qdot,
                              const Eigen::Ref<const Eigen::VectorXd>& qdd) {
  Eigen::MatrixXd regressor(chain.num_joints(), kInertialParametersPerLink * chain.num_joints());
  CalcRegressor(chain, q, qdot, qdd, regressor);
  return regressor;
}

Eigen::VectorXd CalcInverseDynamics(const RigidBodyChain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                                    const Eigen::Ref<const Eigen::VectorXd>& qdot,
                                    const Eigen::Ref<const Eigen::VectorXd>& qdd) {
  std::vector<LinkMotion> motion;
  Eigen::VectorXd tau(chain.num_joints());
  CalcNewtonEulerTorque(chain, q, qdot, qdd, motion, tau, "CalcInverseDynamics");
  return tau;
}

}  // namespace idlearn
