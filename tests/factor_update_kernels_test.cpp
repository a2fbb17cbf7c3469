#include "solvers/factor_update_kernels.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace idlearn {
namespace {

Eigen::VectorXd RandomVector(Eigen::Index n, std::mt19937& rng) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v(i) = uniform(rng);
  return v;
}

bool SameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return false;
  // An empty Eigen vector's data() is null, which memcmp must not be given even for 0 bytes.
  return a.size() == 0 || std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

// The sweep's step written out one entry at a time, as the factor update computed it before the kernels.
void ScalarRotate(Eigen::VectorXd& column, Eigen::VectorXd& w, Eigen::VectorXd& d, Eigen::VectorXd* forward,
                  double forward_pivot, const PlaneRotation& u, const PlaneRotation& g) {
  for (Eigen::Index i = 0; i < column.size(); ++i) {
    const double after_update = (column(i) + u.sin * w(i)) * u.inverse_cos;
    w(i) = u.cos * w(i) - u.sin * after_update;
    const double after_downdate = (after_update - g.sin * d(i)) * g.inverse_cos;
    d(i) = g.cos * d(i) - g.sin * after_downdate;
    column(i) = after_downdate;
  }
  if (forward != nullptr) *forward -= forward_pivot * column;
}

// The kernels reproduce the order in which the default build's Eigen sums (2-lane SSE2 packets, a multiply
// then an add). A build with wider packets or FMA (-march=native) changes Eigen's own order, so there the
// comparisons with Eigen cannot be bitwise; the comparisons with the scalar loops still are.
#if defined(__FMA__)
constexpr bool kBuildHasFma = true;
#else
constexpr bool kBuildHasFma = false;
#endif
constexpr bool kEigenSumsInTheDefaultOrder = Eigen::internal::packet_traits<double>::size == 2 && !kBuildHasFma;
constexpr const char* kEigenSumsInAnotherOrder = "this build's Eigen sums in another order (wider packets or FMA)";

TEST(FactorUpdateKernelsTest, IsaChoicesFallBackToNarrowerPathsWhereTheCpuLacksTheWiderOnes) {
  EXPECT_TRUE(!KernelsUseAvx512() || KernelsUseAvx2());
  EXPECT_FALSE(UseAvx2(KernelIsa::kBaseline));
  EXPECT_FALSE(UseAvx512(KernelIsa::kBaseline));
  EXPECT_FALSE(UseAvx512(KernelIsa::kAvx2));
  EXPECT_EQ(UseAvx2(KernelIsa::kAvx512), KernelsUseAvx2());
  EXPECT_EQ(UseAvx512(KernelIsa::kAuto), KernelsUseAvx512());
  EXPECT_EQ(UseAvx512(KernelIsa::kAvx512), KernelsUseAvx512());
  const std::string name = KernelIsaName();
  EXPECT_EQ(name, KernelsUseAvx512() ? "avx512" : KernelsUseAvx2() ? "avx2" : "sse2");
}

TEST(FactorUpdateKernelsTest, RotationMatchesTheScalarLoopBitwiseOnEveryPath) {
  std::mt19937 rng(7);
  const PlaneRotation update{0.8, 0.6, 1.0 / 0.8};
  const PlaneRotation downdate{0.9, 0.3, 1.0 / 0.9};
  for (const Eigen::Index count : {0, 1, 2, 3, 4, 5, 7, 8, 9, 31, 64, 257}) {
    const Eigen::VectorXd column = RandomVector(count, rng), w = RandomVector(count, rng), d = RandomVector(count, rng);
    const Eigen::VectorXd forward = RandomVector(count, rng), next = RandomVector(count, rng);
    for (const bool with_forward : {false, true}) {
      Eigen::VectorXd ref_column = column, ref_w = w, ref_d = d, ref_forward = forward;
      ScalarRotate(ref_column, ref_w, ref_d, with_forward ? &ref_forward : nullptr, 0.37, update, downdate);
      for (const KernelIsa isa : {KernelIsa::kAuto, KernelIsa::kBaseline, KernelIsa::kAvx2, KernelIsa::kAvx512}) {
        Eigen::VectorXd c = column, ww = w, dd = d, f = forward;
        RotateBelowDiagonal(c.data(), ww.data(), dd.data(), with_forward ? f.data() : nullptr, 0.37, count, update,
                            downdate, count > 0 ? next.data() : nullptr, isa);
        EXPECT_TRUE(SameBits(c, ref_column)) << "count " << count;
        EXPECT_TRUE(SameBits(ww, ref_w)) << "count " << count;
        EXPECT_TRUE(SameBits(dd, ref_d)) << "count " << count;
        EXPECT_TRUE(SameBits(f, ref_forward)) << "count " << count;
      }
    }
  }
}

TEST(FactorUpdateKernelsTest, TwoColumnRotationMatchesTwoScalarLoopsBitwiseOnEveryPath) {
  std::mt19937 rng(5);
  const ColumnRotation first{{0.8, 0.6, 1.0 / 0.8}, {0.9, 0.3, 1.0 / 0.9}, 0.37};
  const ColumnRotation second{{0.6, 0.8, 1.0 / 0.6}, {0.95, 0.2, 1.0 / 0.95}, -1.25};
  for (const Eigen::Index count : {0, 1, 2, 3, 4, 5, 7, 8, 9, 15, 16, 17, 31, 64, 257}) {
    const Eigen::VectorXd a = RandomVector(count, rng), b = RandomVector(count, rng);
    const Eigen::VectorXd w = RandomVector(count, rng), d = RandomVector(count, rng);
    const Eigen::VectorXd forward = RandomVector(count, rng), next = RandomVector(count + 1, rng);
    for (const bool with_forward : {false, true}) {
      // The reference: column `first` over all entries, then column `second`, one entry at a time.
      Eigen::VectorXd ref_a = a, ref_b = b, ref_w = w, ref_d = d, ref_forward = forward;
      Eigen::VectorXd* ref_f = with_forward ? &ref_forward : nullptr;
      ScalarRotate(ref_a, ref_w, ref_d, ref_f, first.forward_pivot, first.update, first.downdate);
      ScalarRotate(ref_b, ref_w, ref_d, ref_f, second.forward_pivot, second.update, second.downdate);
      for (const KernelIsa isa : {KernelIsa::kAuto, KernelIsa::kBaseline, KernelIsa::kAvx2, KernelIsa::kAvx512}) {
        for (const bool with_next : {false, true}) {
          Eigen::VectorXd aa = a, bb = b, ww = w, dd = d, f = forward;
          RotateTwoColumnsBelowDiagonal(aa.data(), bb.data(), ww.data(), dd.data(), with_forward ? f.data() : nullptr,
                                        count, first, second, with_next ? next.data() : nullptr,
                                        with_next ? next.data() + 1 : nullptr, isa);
          const std::string where = "count " + std::to_string(count) + (with_forward ? " with" : " without") +
                                    " forward, isa " + std::to_string(static_cast<int>(isa));
          EXPECT_TRUE(SameBits(aa, ref_a)) << where;
          EXPECT_TRUE(SameBits(bb, ref_b)) << where;
          EXPECT_TRUE(SameBits(ww, ref_w)) << where;
          EXPECT_TRUE(SameBits(dd, ref_d)) << where;
          EXPECT_TRUE(SameBits(f, ref_forward)) << where;
        }
      }
    }
  }
}

TEST(FactorUpdateKernelsTest, TwoProductsMatchEigensProductsBitwise) {
  if (!kEigenSumsInTheDefaultOrder) GTEST_SKIP() << kEigenSumsInAnotherOrder;
  std::mt19937 rng(11);
  // Column counts below and above Eigen's blocking threshold (128), strides on both sides of 4000 doubles.
  for (const Eigen::Index stride : {700, 5000}) {
    for (const Eigen::Index cols : {0, 1, 2, 15, 16, 17, 127, 128, 129, 300}) {
      for (const Eigen::Index rows : {2, 3, 7, 8, 9, 17, 64, 301}) {
        if (rows > stride) continue;
        Eigen::MatrixXd storage(stride, cols);
        for (Eigen::Index j = 0; j < cols; ++j) storage.col(j) = RandomVector(stride, rng);
        const auto a = storage.topRows(rows);
        const Eigen::VectorXd x = RandomVector(cols, rng), y = RandomVector(cols, rng);
        const Eigen::VectorXd u0 = RandomVector(rows, rng), v0 = RandomVector(rows, rng);
        Eigen::VectorXd ref_u = u0, ref_v = v0;
        ref_u.noalias() -= a * x;
        ref_v.noalias() -= a * y;
        for (const KernelIsa isa : {KernelIsa::kAuto, KernelIsa::kBaseline, KernelIsa::kAvx2, KernelIsa::kAvx512}) {
          Eigen::VectorXd u = u0, v = v0;
          SubtractTwoProducts(a.data(), stride, rows, cols, x.data(), y.data(), u.data(), v.data(), isa);
          EXPECT_TRUE(SameBits(u, ref_u)) << "stride " << stride << " cols " << cols << " rows " << rows;
          EXPECT_TRUE(SameBits(v, ref_v)) << "stride " << stride << " cols " << cols << " rows " << rows;
        }
      }
    }
  }
}

// Row counts around every blocking branch and tail of both widths (chunks of 8 vectors, 1-7 vectors, an
// overlapping last vector, fewer rows than lanes); column counts below and above Eigen's blocking threshold.
const Eigen::Index kProductRows[] = {2,  3,  4,  5,  6,  7,  8,  9,  15,  16,  17,  23, 29,
                                     31, 32, 33, 47, 50, 63, 64, 65, 127, 128, 129, 301};
const Eigen::Index kProductCols[] = {1, 2, 3, 7, 8, 9, 16, 17, 50, 127, 128, 129, 300};

TEST(FactorUpdateKernelsTest, StridedProductMatchesTheFactorisationsEigenProductBitwiseOnEveryPath) {
  if (!kEigenSumsInTheDefaultOrder) GTEST_SKIP() << kEigenSumsInAnotherOrder;
  // The left-looking Cholesky step: column j below the diagonal less the rows below j times row j of L.
  std::mt19937 rng(19);
  for (const Eigen::Index stride : {700, 5000}) {
    for (const Eigen::Index j : kProductCols) {
      if (stride > 700 && j < 128) continue;  // the stride changes only the blocking of >= 128 columns
      for (const Eigen::Index below : kProductRows) {
        const Eigen::Index n = j + below;
        if (n > stride) continue;
        Eigen::MatrixXd storage = Eigen::MatrixXd::Zero(stride, j + 1);
        for (Eigen::Index c = 0; c <= j; ++c) storage.col(c).head(n) = RandomVector(n, rng);
        Eigen::MatrixXd reference_storage = storage;
        Eigen::Ref<Eigen::MatrixXd> reference = reference_storage.topRows(n);
        reference.col(j).tail(below).noalias() -=
            reference.block(j, 0, below, j) * reference.row(j).head(j).transpose();
        for (const KernelIsa isa : {KernelIsa::kAuto, KernelIsa::kBaseline, KernelIsa::kAvx2, KernelIsa::kAvx512}) {
          Eigen::MatrixXd result = storage;
          SubtractProduct(result.data() + j, stride, below, j, result.data() + j, stride, result.col(j).data() + j,
                          isa);
          EXPECT_TRUE(SameBits(result.col(j), reference_storage.col(j)))
              << "stride " << stride << " j " << j << " below " << below;
        }
      }
    }
  }
}

TEST(FactorUpdateKernelsTest, AssignedProductMatchesEigensProductBitwiseOnEveryPath) {
  if (!kEigenSumsInTheDefaultOrder) GTEST_SKIP() << kEigenSumsInAnotherOrder;
  std::mt19937 rng(23);
  // The gradient's product: z = Z2 l with Z2 the trailing block of K^-1 (a corner of a larger matrix).
  for (const Eigen::Index below : kProductRows) {
    Eigen::MatrixXd inverse_storage = Eigen::MatrixXd::Zero(below + 40, below + 40);
    Eigen::MatrixXd factor_storage = Eigen::MatrixXd::Zero(below + 40, below + 40);
    for (Eigen::Index c = 0; c <= below; ++c) {
      inverse_storage.col(c).head(below + 1) = RandomVector(below + 1, rng);
      factor_storage.col(c).head(below + 1) = RandomVector(below + 1, rng);
    }
    auto inverse = inverse_storage.topLeftCorner(below + 1, below + 1);
    const auto l = factor_storage.col(0).segment(1, below);
    Eigen::MatrixXd reference_storage = inverse_storage;
    auto reference = reference_storage.topLeftCorner(below + 1, below + 1);
    auto z = reference.col(0).segment(1, below);
    z.noalias() = reference.block(1, 1, below, below) * l;
    for (const KernelIsa isa : {KernelIsa::kAuto, KernelIsa::kBaseline, KernelIsa::kAvx2, KernelIsa::kAvx512}) {
      Eigen::MatrixXd result = inverse_storage;
      AssignProduct(&result(1, 1), result.outerStride(), below, below, l.data(), result.col(0).data() + 1, isa);
      EXPECT_TRUE(SameBits(result.col(0), reference_storage.col(0))) << "below " << below;
    }
    (void)inverse;
  }
  // Rectangular, with both strides' blocking; entries of zero size and sign included.
  for (const Eigen::Index stride : {700, 5000}) {
    for (const Eigen::Index cols : kProductCols) {
      if (stride > 700 && cols < 128) continue;
      for (const Eigen::Index rows : kProductRows) {
        if (rows > stride) continue;
        Eigen::MatrixXd storage = Eigen::MatrixXd::Zero(stride, cols);
        for (Eigen::Index c = 0; c < cols; ++c) storage.col(c).head(rows) = RandomVector(rows, rng);
        storage(0, 0) = -0.0;
        const auto a = storage.topRows(rows);
        Eigen::VectorXd x = RandomVector(cols, rng);
        x(0) = 0.0;
        Eigen::VectorXd reference(rows);
        reference.noalias() = a * x;
        for (const KernelIsa isa : {KernelIsa::kAuto, KernelIsa::kBaseline, KernelIsa::kAvx2, KernelIsa::kAvx512}) {
          Eigen::VectorXd u = RandomVector(rows, rng);
          AssignProduct(storage.data(), stride, rows, cols, x.data(), u.data(), isa);
          EXPECT_TRUE(SameBits(u, reference)) << "stride " << stride << " cols " << cols << " rows " << rows;
        }
      }
    }
  }
}

TEST(FactorUpdateKernelsTest, LowerSolveMatchesEigensSolveBitwiseOnEveryPath) {
  if (!kEigenSumsInTheDefaultOrder) GTEST_SKIP() << kEigenSumsInAnotherOrder;
  std::mt19937 rng(17);
  for (const Eigen::Index stride : {301, 5000}) {
    for (const Eigen::Index n : {1, 2, 3, 7, 8, 9, 15, 16, 17, 23, 63, 64, 65, 300}) {
      if (n > stride) continue;
      Eigen::MatrixXd storage(stride, n);
      for (Eigen::Index j = 0; j < n; ++j) storage.col(j) = RandomVector(stride, rng);
      for (Eigen::Index j = 0; j < n; ++j) storage(j, j) = 1.5 + storage(j, j);
      const auto factor = storage.topRows(n);
      Eigen::VectorXd b = RandomVector(n, rng);
      b(0) = 0.0;  // Eigen skips the column of a zero entry
      Eigen::VectorXd reference = b;
      factor.triangularView<Eigen::Lower>().solveInPlace(reference);
      for (const KernelIsa isa : {KernelIsa::kAuto, KernelIsa::kBaseline, KernelIsa::kAvx2, KernelIsa::kAvx512}) {
        Eigen::VectorXd x = b;
        SolveLower(storage.data(), stride, n, x.data(), isa);
        EXPECT_TRUE(SameBits(x, reference)) << "stride " << stride << " n " << n;
      }
    }
  }
}

TEST(FactorUpdateKernelsTest, TransposedSolveMatchesEigensSolveBitwise) {
  if (!kEigenSumsInTheDefaultOrder) GTEST_SKIP() << kEigenSumsInAnotherOrder;
  std::mt19937 rng(13);
  for (const Eigen::Index stride : {301, 5000}) {
    for (const Eigen::Index n : {1, 2, 3, 7, 8, 9, 15, 16, 17, 63, 64, 65, 300}) {
      if (n > stride) continue;
      Eigen::MatrixXd storage(stride, n);
      for (Eigen::Index j = 0; j < n; ++j) storage.col(j) = RandomVector(stride, rng);
      for (Eigen::Index j = 0; j < n; ++j) storage(j, j) = 1.5 + storage(j, j);  // a well-conditioned factor
      const auto factor = storage.topRows(n);
      Eigen::VectorXd b = RandomVector(n, rng);
      b(n / 2) = 0.0;  // Eigen skips the division of a zero entry
      Eigen::VectorXd reference = b;
      factor.triangularView<Eigen::Lower>().transpose().solveInPlace(reference);
      Eigen::VectorXd x = b;
      SolveTransposedLower(storage.data(), stride, n, x.data());
      EXPECT_TRUE(SameBits(x, reference)) << "stride " << stride << " n " << n;
    }
  }
}

}  // namespace
}  // namespace idlearn
