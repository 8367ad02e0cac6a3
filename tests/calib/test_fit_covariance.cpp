// The covariance every calibration fit reports (calib/src/fit_covariance.hpp), on linear
// least-squares problems small enough to solve by hand: the numbers below are derived in the
// comments, not read from the code.
#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <vector>

#include "../../calib/src/fit_covariance.hpp"  // private to calib: no include path reaches it

namespace inswb::calib::detail {
namespace {

// Ceres' dense SVD of a 3×2 Jacobian: round-off of order 1e-15 on numbers of order 1.
constexpr double kSvdTol = 1e-12;

// A straight line y = a + b·x through three points of equal σ, as one block {a, b} or two.
// x = 0, 1, 2 and σ = 0.5, so the weighted Jacobian has rows −(1, x)/σ and
//   JᵀJ = (1/σ²) [[n, Σx], [Σx, Σx²]] = 4 [[3, 3], [3, 5]],  det[[3, 3], [3, 5]] = 15 − 9 = 6,
//   (JᵀJ)⁻¹ = (1/4)(1/6) [[5, −3], [−3, 3]] = [[5, −3], [−3, 3]] / 24.
constexpr double kX[3] = {0.0, 1.0, 2.0};
constexpr double kInvSigma = 2.0;

struct LinePoint {
  double x, y;
  template <typename T>
  bool operator()(const T* ab, T* r) const {
    r[0] = (T(y) - ab[0] - ab[1] * T(x)) * T(kInvSigma);
    return true;
  }
};

struct LinePointTwoBlocks {
  double x, y;
  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    r[0] = (T(y) - a[0] - b[0] * T(x)) * T(kInvSigma);
    return true;
  }
};

// Ceres' cost ½ Σ r² of the problem at its current parameters, and whether its gradient is zero
// there (the parameters are the least-squares solution).
double cost_at_minimum(ceres::Problem& problem) {
  double cost = 0.0;
  std::vector<double> gradient;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, &gradient, nullptr);
  for (double g : gradient) EXPECT_NEAR(g, 0.0, kSvdTol) << "not the least-squares solution";
  return cost;
}

void add_line(ceres::Problem& problem, const double (&y)[3], double* ab) {
  for (int i = 0; i < 3; ++i)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<LinePoint, 1, 2>(new LinePoint{kX[i], y[i]}), nullptr, ab);
}

TEST(ReducedChiSquare, IsTwiceTheCostOverTheDegreesOfFreedom) {
  // Ceres' cost is ½ Σ r²: a cost of 12 is χ² = 24; 3 residuals − 2 parameters leave 1 dof.
  EXPECT_DOUBLE_EQ(reduced_chi_square(12.0, 3.0, 2.0), 24.0);
  // 30 residuals, 9 parameters: χ² = 2 · 10.5 = 21 over 21 dof.
  EXPECT_DOUBLE_EQ(reduced_chi_square(10.5, 30.0, 9.0), 1.0);
}

TEST(ReducedChiSquare, IsZeroWhenNoDegreeOfFreedomIsLeft) {
  EXPECT_EQ(reduced_chi_square(5.0, 9.0, 9.0), 0.0);
  EXPECT_EQ(reduced_chi_square(5.0, 6.0, 9.0), 0.0);
}

TEST(InflatedCovariance, AFitWorseThanItsNoiseWidensTheCovarianceByTheReducedChiSquare) {
  // y = 0, 3, 0. Normal equations [[3, 3], [3, 5]] (a, b) = (Σy, Σxy) = (3, 3): b = 0, a = 1.
  // Residuals y − a − b·x = −1, 2, −1, weighted −2, 4, −2: χ² = 4 + 16 + 4 = 24, cost 12,
  // dof 1, χ²/dof = 24, so the covariance is 24 · [[5, −3], [−3, 3]] / 24 = [[5, −3], [−3, 3]].
  ceres::Problem problem;
  double ab[2] = {1.0, 0.0};
  const double y[3] = {0.0, 3.0, 0.0};
  add_line(problem, y, ab);
  const double cost = cost_at_minimum(problem);
  EXPECT_NEAR(cost, 12.0, kSvdTol);
  const double chi2 = reduced_chi_square(cost, 3.0, 2.0);
  EXPECT_NEAR(chi2, 24.0, kSvdTol);

  for (NullSpace null_space : {NullSpace::kRefuse, NullSpace::kDrop}) {  // full rank: both agree
    const auto C = inflated_covariance(problem, {{ab, 2}}, chi2, null_space);
    ASSERT_TRUE(C.has_value());
    ASSERT_EQ(C->size(), 1u);
    const Eigen::MatrixXd& c = C->front();
    ASSERT_EQ(c.rows(), 2);
    ASSERT_EQ(c.cols(), 2);
    EXPECT_NEAR(c(0, 0), 5.0, kSvdTol);
    EXPECT_NEAR(c(0, 1), -3.0, kSvdTol);
    EXPECT_NEAR(c(1, 0), -3.0, kSvdTol);
    EXPECT_NEAR(c(1, 1), 3.0, kSvdTol);
  }
}

TEST(InflatedCovariance, AFitBetterThanItsNoiseKeepsTheCovarianceOfTheNoise) {
  // y = 1 + 2x exactly: χ² = 0, and max(1, 0) = 1 leaves (JᵀJ)⁻¹ = [[5, −3], [−3, 3]] / 24
  // (a perfect fit is no reason to claim a σ below the noise).
  double ab[2] = {1.0, 2.0};
  const double y[3] = {1.0, 3.0, 5.0};
  ceres::Problem problem;
  add_line(problem, y, ab);
  const double cost = cost_at_minimum(problem);
  EXPECT_NEAR(cost, 0.0, kSvdTol);
  // A reduced χ² of 0.5 (a fit half as noisy as its σ say) is not used to narrow it either.
  for (double chi2 : {reduced_chi_square(cost, 3.0, 2.0), 0.5}) {
    const auto C = inflated_covariance(problem, {{ab, 2}}, chi2, NullSpace::kRefuse);
    ASSERT_TRUE(C.has_value());
    const Eigen::MatrixXd& c = C->front();
    EXPECT_NEAR(c(0, 0), 5.0 / 24.0, kSvdTol);
    EXPECT_NEAR(c(0, 1), -3.0 / 24.0, kSvdTol);
    EXPECT_NEAR(c(1, 1), 3.0 / 24.0, kSvdTol);
  }
}

TEST(InflatedCovariance, SeparateBlocksEachGetTheirOwnBlockAndNoCrossTerm) {
  // a and b as two blocks of one parameter: the diagonal of the joint covariance above,
  // 24 · 5/24 = 5 for a and 24 · 3/24 = 3 for b; the −3 between them is not returned.
  ceres::Problem problem;
  double a = 1.0, b = 0.0;  // the solution above
  const double y[3] = {0.0, 3.0, 0.0};
  for (int i = 0; i < 3; ++i)
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<LinePointTwoBlocks, 1, 1, 1>(new LinePointTwoBlocks{kX[i], y[i]}), nullptr, &a,
        &b);
  const auto C = inflated_covariance(problem, {{&a, 1}, {&b, 1}},
                                     reduced_chi_square(cost_at_minimum(problem), 3.0, 2.0), NullSpace::kRefuse);
  ASSERT_TRUE(C.has_value());
  ASSERT_EQ(C->size(), 2u);
  EXPECT_NEAR((*C)[0](0, 0), 5.0, kSvdTol);
  EXPECT_NEAR((*C)[1](0, 0), 3.0, kSvdTol);
}

// Two parameters seen only as their sum: r_i = (y_i − (p0 + p1)) / σ with σ = 1, two points.
// Every Jacobian row is −(1, 1), so JᵀJ = 2 [[1, 1], [1, 1]]: eigenvalue 4 along v = (1, 1)/√2,
// 0 along (1, −1)/√2. Its pseudo-inverse keeps v only: v vᵀ / 4 = [[1, 1], [1, 1]] / 8.
struct SumOnly {
  double y;
  template <typename T>
  bool operator()(const T* p, T* r) const {
    r[0] = T(y) - (p[0] + p[1]);
    return true;
  }
};

TEST(InflatedCovariance, AnUndeterminedDirectionIsRefusedOrDroppedAsAsked) {
  ceres::Problem problem;
  double p[2] = {0.0, 0.0};
  for (double y : {1.0, 3.0})
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<SumOnly, 1, 2>(new SumOnly{y}), nullptr, p);
  EXPECT_FALSE(inflated_covariance(problem, {{p, 2}}, 0.0, NullSpace::kRefuse).has_value());
  // Dropped: the pseudo-inverse, then × max(1, χ²/dof). Here χ²/dof = 3 is given (not fitted),
  // so each element is 3/8.
  const auto C = inflated_covariance(problem, {{p, 2}}, 3.0, NullSpace::kDrop);
  ASSERT_TRUE(C.has_value());
  const Eigen::MatrixXd& c = C->front();
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) EXPECT_NEAR(c(i, j), 3.0 / 8.0, kSvdTol) << i << "," << j;
}

}  // namespace
}  // namespace inswb::calib::detail
