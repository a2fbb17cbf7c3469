#include "blocks/models/diagonal_inertia_model.h"

#include <stdexcept>

namespace idlearn {

DiagonalInertiaModel::DiagonalInertiaModel(const Eigen::VectorXd& inertia) : inertia_(inertia) {
  if (inertia_.size() < 1 || !inertia_.allFinite() || (inertia_.array() <= 0.0).any()) {
    throw std::invalid_argument("DiagonalInertiaModel: inertia must have >= 1 entries, each finite and > 0");
  }
}

void DiagonalInertiaModel::CalcTorque(const Eigen::Ref<const Eigen::VectorXd>&,
                                      const Eigen::Ref<const Eigen::VectorXd>&,
                                      const Eigen::Ref<const Eigen::VectorXd>& qdd, Eigen::Ref<Eigen::VectorXd> tau,
                                      BlockWorkspace*) const {
  tau = inertia_.cwiseProduct(qdd);
}

}  // namespace idlearn
