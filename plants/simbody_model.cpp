#include "plants/simbody_model.h"

#include <Eigen/Geometry>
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
