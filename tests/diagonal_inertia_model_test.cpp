#include "blocks/models/diagonal_inertia_model.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace idlearn {
namespace {

TEST(DiagonalInertiaModelTest, TorqueIsInertiaTimesAccelerationWhateverTheState) {
  const DiagonalInertiaModel model(Eigen::Vector3d(2.5, 0.5, 10.0));
  EXPECT_EQ(model.num_joints(), 3);
  EXPECT_EQ(model.MakeWorkspace(), nullptr);
  const Eigen::Vector3d qdd(1.0, -4.0, 0.25);
  for (const Eigen::Vector3d& q : {Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(1.0, -2.0, 3.0)}) {
    for (const Eigen::Vector3d& qdot : {Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(-5.0, 6.0, 0.1)}) {
      Eigen::VectorXd tau = Eigen::VectorXd::Constant(3, std::nan(""));
      model.CalcTorque(q, qdot, qdd, tau, nullptr);
      EXPECT_EQ(tau, Eigen::Vector3d(2.5 * 1.0, 0.5 * -4.0, 10.0 * 0.25));  // h_hat = 0
    }
  }
}

TEST(DiagonalInertiaModelTest, WritesIntoASegmentOfALargerVector) {
  const DiagonalInertiaModel model(Eigen::Vector2d(2.5, 2.5));
  Eigen::VectorXd storage = Eigen::VectorXd::Zero(4);
  model.CalcTorque(Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), Eigen::Vector2d(2.0, -1.0), storage.segment(1, 2),
                   nullptr);
  EXPECT_EQ(storage, Eigen::Vector4d(0.0, 5.0, -2.5, 0.0));
}

TEST(DiagonalInertiaModelTest, RejectsNonPositiveOrNonFiniteInertia) {
  EXPECT_THROW(DiagonalInertiaModel(Eigen::VectorXd(0)), std::invalid_argument);
  EXPECT_THROW(DiagonalInertiaModel(Eigen::Vector2d(1.0, 0.0)), std::invalid_argument);
  EXPECT_THROW(DiagonalInertiaModel(Eigen::Vector2d(-1.0, 1.0)), std::invalid_argument);
  EXPECT_THROW(DiagonalInertiaModel(Eigen::Vector2d(1.0, std::nan(""))), std::invalid_argument);
  EXPECT_THROW(DiagonalInertiaModel(Eigen::Vector2d(std::numeric_limits<double>::infinity(), 1.0)),
               std::invalid_argument);
}

}  // namespace
}  // namespace idlearn
