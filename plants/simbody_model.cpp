#include "plants/simbody_model.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace idlearn {
namespace {

Eigen::Vector3d ToEigen(const SimTK::Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

Eigen::Matrix3d ToEigen(const SimTK::Mat33& m) {
  Eigen::Matrix3d result;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) result(i, j) = m(i, j);
  }
  return result;
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

std::string Plural(int n, const char* what) { return std::to_string(n) + " " + what + (n == 1 ? "" : "s"); }

}  // namespace

void PrepareSimbodyModel(SimbodyModel& model) {
  model.default_state = model.system.realizeTopology();
  model.system.realizeModel(model.default_state);
  const SimTK::State& state = model.default_state;
  const int nq = state.getNQ();
  const int nu = state.getNU();
  if (nu < 1) throw std::invalid_argument("SimbodyPlant: the Simbody system has no mobilities (needs >= 1)");
  if (nq != nu) {
    throw std::invalid_argument("SimbodyPlant: the Simbody system has " + Plural(nq, "coordinate") + " but " +
                                Plural(nu, "speed") + "; only joints with qdot = u (pin, slider, ...) are supported");
  }
  if (model.matter.getNumConstraints() != 0) {
    throw std::invalid_argument("SimbodyPlant: the Simbody system has " +
                                Plural(model.matter.getNumConstraints(), "constraint") + "; none are supported");
  }
  if (state.getNZ() != 0) {
    throw std::invalid_argument("SimbodyPlant: the Simbody system has " +
                                Plural(state.getNZ(), "auxiliary continuous state variable") +
                                " (z); only (q, u) are integrated");
  }
  const int num_bodies = model.matter.getNumBodies();
  model.parent.assign(num_bodies, -1);
  model.u_begin.assign(num_bodies, 0);
  model.u_count.assign(num_bodies, 0);
  for (int b = 1; b < num_bodies; ++b) {
    const SimTK::MobilizedBody& body = model.matter.getMobilizedBody(SimTK::MobilizedBodyIndex(b));
    model.parent[b] = body.getParentMobilizedBody().getMobilizedBodyIndex();
    model.u_begin[b] = body.getFirstUIndex(state);
    model.u_count[b] = body.getNumU(state);
  }

  // The tree's constant data (Instance-stage values of a realized copy of the default state).
  SimTK::State instance_state = state;
  model.system.realize(instance_state, SimTK::Stage::Instance);
  model.tree.assign(num_bodies, SimbodyModel::TreeBody{});
  bool supported = model.uniform_gravity_m_per_s2.has_value();
  using Joint = SimbodyModel::TreeBody::Joint;
  for (int b = 1; b < num_bodies; ++b) {
    const SimTK::MobilizedBody& body = model.matter.getMobilizedBody(SimTK::MobilizedBodyIndex(b));
    SimbodyModel::TreeBody& tree_body = model.tree[b];
    if (SimTK::MobilizedBody::Pin::isInstanceOf(body)) {
      tree_body.joint = Joint::kPin;
    } else if (SimTK::MobilizedBody::Slider::isInstanceOf(body)) {
      tree_body.joint = Joint::kSlider;
    } else if (SimTK::MobilizedBody::Weld::isInstanceOf(body)) {
      tree_body.joint = Joint::kWeld;
    } else {
      supported = false;
    }
    const SimTK::Transform& X_PF = body.getInboardFrame(instance_state);
    const SimTK::Transform X_MB = ~body.getOutboardFrame(instance_state);
    tree_body.R_PF = ToEigen(X_PF.R().asMat33());
    tree_body.p_PF = ToEigen(X_PF.p());
    tree_body.R_MB = ToEigen(X_MB.R().asMat33());
    tree_body.p_MB = ToEigen(X_MB.p());
    const SimTK::MassProperties& mass_properties = body.getBodyMassProperties(instance_state);
    tree_body.mass = mass_properties.getMass();
    tree_body.com_B = ToEigen(mass_properties.getMassCenter());
    tree_body.inertia_B = ToEigen(mass_properties.calcInertia().toMat33());
    tree_body.columns = std::max(model.tree[model.parent[b]].columns, model.u_begin[b] + model.u_count[b]);
  }
  model.tree_dynamics = supported;
}

TreeDynamicsWorkspace::TreeDynamicsWorkspace(const SimbodyModel& model, int num_mobilities)
    : R_GB(model.tree.size(), Eigen::Matrix3d::Identity()),
      p_GB(model.tree.size(), Eigen::Vector3d::Zero()),
      omega(model.tree.size(), Eigen::Vector3d::Zero()),
      alpha(model.tree.size(), Eigen::Vector3d::Zero()),
      acceleration(model.tree.size(), Eigen::Vector3d::Zero()),
      jacobian(Eigen::MatrixXd::Zero(6 * static_cast<Eigen::Index>(model.tree.size()), num_mobilities)),
      jacobian_transpose_inertia(num_mobilities, 6) {}

void CalcTreeForwardDynamics(const SimbodyModel& model, const double* q, const double* u, TreeDynamicsWorkspace& ws,
                             Eigen::MatrixXd& mass_matrix, Eigen::VectorXd& generalized_force) {
  using Joint = SimbodyModel::TreeBody::Joint;
  const Eigen::Vector3d g = *model.uniform_gravity_m_per_s2;
  const int num_bodies = static_cast<int>(model.tree.size());
  mass_matrix.setZero();
  Eigen::Matrix<double, 6, 6> inertia;
  Eigen::Matrix<double, 6, 1> bias;
  for (int b = 1; b < num_bodies; ++b) {  // parents precede children; Ground's entries stay zero/identity
    const SimbodyModel::TreeBody& body = model.tree[b];
    const int p = model.parent[b];
    const int k = model.u_begin[b];
    const Eigen::Index cols = body.columns;  // J_b's other columns are zero
    // Position: X_GF = X_GP X_PF, X_GM = X_GF X_FM(q), X_GB = X_GM X_MB.
    const Eigen::Matrix3d R_GF = ws.R_GB[p] * body.R_PF;
    const Eigen::Vector3d p_GF = ws.p_GB[p] + ws.R_GB[p] * body.p_PF;
    Eigen::Matrix3d R_GM = R_GF;
    Eigen::Vector3d p_GM = p_GF;
    Eigen::Vector3d axis = Eigen::Vector3d::Zero();  // the joint axis in Ground (rotation or translation)
    double speed = 0.0;
    if (body.joint == Joint::kPin) {
      const double c = std::cos(q[k]), s = std::sin(q[k]);
      R_GM.col(0) = c * R_GF.col(0) + s * R_GF.col(1);
      R_GM.col(1) = -s * R_GF.col(0) + c * R_GF.col(1);
      axis = R_GF.col(2);
      speed = u[k];
    } else if (body.joint == Joint::kSlider) {
      p_GM += q[k] * R_GF.col(0);
      axis = R_GF.col(0);
      speed = u[k];
    }
    ws.R_GB[b] = R_GM * body.R_MB;
    ws.p_GB[b] = p_GM + R_GM * body.p_MB;
    const Eigen::Vector3d r = ws.p_GB[b] - ws.p_GB[p];  // parent origin to body origin
    const Eigen::Vector3d d = ws.p_GB[b] - p_GM;        // joint (M) origin to body origin
    // Jacobian of the body origin's spatial velocity [angular; linear]: the parent's, shifted, plus H.
    auto J_b = ws.jacobian.middleRows<6>(6 * b);
    const auto J_p = ws.jacobian.middleRows<6>(6 * p);
    for (Eigen::Index col = 0; col < model.tree[p].columns; ++col) {
      const Eigen::Vector3d w = J_p.col(col).head<3>();
      J_b.col(col).head<3>() = w;
      J_b.col(col).tail<3>() = J_p.col(col).tail<3>() + w.cross(r);
    }
    const Eigen::Vector3d& omega_p = ws.omega[p];
    Eigen::Vector3d relative_velocity = Eigen::Vector3d::Zero();       // of the body origin in P, times u
    Eigen::Vector3d relative_velocity_rate = Eigen::Vector3d::Zero();  // its time derivative at udot = 0
    ws.omega[b] = omega_p;
    ws.alpha[b] = ws.alpha[p];
    if (body.joint == Joint::kPin) {
      const Eigen::Vector3d h_linear = axis.cross(d);
      J_b.col(k) << axis, h_linear;
      ws.omega[b] += speed * axis;
      relative_velocity = speed * h_linear;
      // d(axis)/dt = omega_p x axis (fixed in P); d(d)/dt = omega_b x d (d is fixed in B).
      relative_velocity_rate = speed * (omega_p.cross(axis).cross(d) + axis.cross(ws.omega[b].cross(d)));
      ws.alpha[b] += omega_p.cross(speed * axis);
    } else if (body.joint == Joint::kSlider) {
      J_b.col(k) << Eigen::Vector3d::Zero(), axis;
      relative_velocity = speed * axis;
      relative_velocity_rate = speed * omega_p.cross(axis);
    }
    ws.acceleration[b] = ws.acceleration[p] + ws.alpha[p].cross(r) + omega_p.cross(omega_p.cross(r)) +
                         omega_p.cross(relative_velocity) + relative_velocity_rate;
    // Spatial inertia about B's origin in Ground: [[I_o, m S(c)], [-m S(c), m 1]] (c: origin to COM).
    const Eigen::Matrix3d& R = ws.R_GB[b];
    const double m = body.mass;
    const Eigen::Vector3d c = R * body.com_B;
    const Eigen::Matrix3d I_o = R * body.inertia_B * R.transpose();
    Eigen::Matrix3d S;
    S << 0.0, -c.z(), c.y(), c.z(), 0.0, -c.x(), -c.y(), c.x(), 0.0;
    S *= m;
    inertia.topLeftCorner<3, 3>() = I_o;
    inertia.topRightCorner<3, 3>() = S;
    inertia.bottomLeftCorner<3, 3>() = -S;
    inertia.bottomRightCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
    auto JtI = ws.jacobian_transpose_inertia.topRows(cols);
    JtI.noalias() = J_b.leftCols(cols).transpose() * inertia;
    mass_matrix.topLeftCorner(cols, cols).noalias() += JtI.lazyProduct(J_b.leftCols(cols));
    // Newton-Euler about the origin O at udot = 0, minus gravity at the COM:
    // force m (a_O + alpha x c + omega x (omega x c) - g), torque I_o alpha + omega x I_o omega + m c x (a_O - g).
    const Eigen::Vector3d& omega = ws.omega[b];
    const Eigen::Vector3d& alpha = ws.alpha[b];
    const Eigen::Vector3d a_minus_g = ws.acceleration[b] - g;
    bias.head<3>() = I_o * alpha + omega.cross(I_o * omega) + m * c.cross(a_minus_g);
    bias.tail<3>() = m * (a_minus_g + alpha.cross(c) + omega.cross(omega.cross(c)));
    generalized_force.head(cols).noalias() -= J_b.leftCols(cols).transpose() * bias;
  }
}

void CalcBodyJacobianAndInertia(const SimbodyModel& model, const SimTK::State& state, int b, Eigen::MatrixXd& jacobian,
                                Eigen::Matrix<double, 6, 6>& inertia) {
  const SimTK::MobilizedBody& body = model.matter.getMobilizedBody(SimTK::MobilizedBodyIndex(b));
  const SimTK::Transform& X_GB = body.getBodyTransform(state);
  const int p = model.parent[b];
  const Eigen::Vector3d offset =
      ToEigen(X_GB.p() - model.matter.getMobilizedBody(SimTK::MobilizedBodyIndex(p)).getBodyTransform(state).p());
  // J_b = (parent's J shifted from P's origin to B's origin) + this mobilizer's hinge columns.
  auto J_b = jacobian.middleRows<6>(6 * b);
  const auto J_p = jacobian.middleRows<6>(6 * p);
  for (Eigen::Index c = 0; c < jacobian.cols(); ++c) {
    const Eigen::Vector3d w = J_p.col(c).head<3>();
    J_b.col(c).head<3>() = w;
    J_b.col(c).tail<3>() = J_p.col(c).tail<3>() + w.cross(offset);
  }
  for (int k = 0; k < model.u_count[b]; ++k) {
    const SimTK::SpatialVec h = body.getHCol(state, SimTK::MobilizerUIndex(k));
    J_b.col(model.u_begin[b] + k) << h[0][0], h[0][1], h[0][2], h[1][0], h[1][1], h[1][2];
  }
  // Spatial inertia about B's origin in Ground: [[I_o, m S(c)], [-m S(c), m 1]] (c: B origin to COM).
  const SimTK::MassProperties& mass_properties = body.getBodyMassProperties(state);
  const double m = mass_properties.getMass();
  const Eigen::Matrix3d R = ToEigen(X_GB.R().asMat33());
  const Eigen::Vector3d c = R * ToEigen(mass_properties.getMassCenter());
  const Eigen::Matrix3d S = m * Skew(c);
  inertia.topLeftCorner<3, 3>() = R * ToEigen(mass_properties.calcInertia().toMat33()) * R.transpose();
  inertia.topRightCorner<3, 3>() = S;
  inertia.bottomLeftCorner<3, 3>() = -S;
  inertia.bottomRightCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
}

}  // namespace idlearn
