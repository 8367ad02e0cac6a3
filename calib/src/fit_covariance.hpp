#pragma once
// Private: the parameter covariance every calibration fit reports (accelerometer, gyro on the
// table, gyro from poses), from Ceres' dense SVD of the weighted Jacobian at the solution and
// widened by the fit's reduced χ² when the residuals are larger than their σ say.
#include <ceres/ceres.h>

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace inswb::calib::detail {

/// χ²/dof of a fit whose residuals are in σ units. Ceres' cost is ½ Σ r², so χ² = 2 · cost;
/// dof = residuals − free parameters. 0 when no degree of freedom is left.
double reduced_chi_square(double final_cost, double residuals, double free_parameters);

/// One parameter block of a problem: the array given to AddResidualBlock, and its length.
struct ParameterBlock {
  const double* values = nullptr;
  int size = 0;
};

/// What the covariance does with a direction the Jacobian does not determine
/// (ceres::Covariance::Options::null_space_rank).
enum class NullSpace {
  kRefuse,  ///< null_space_rank 0: a rank-deficient Jacobian has no covariance
  kDrop,    ///< null_space_rank −1: the undetermined directions are dropped; the caller checks the conditioning
};

/// The covariance of each block with itself (no cross terms between blocks), in the problem's
/// parameter units: (JᵀJ)⁻¹ × max(1, χ²/dof). A fit worse than its noise widens the σ instead of
/// claiming the noise floor; a better one keeps the σ of the noise (the Particle Data Group's scale
/// factor S = √(χ²/dof), applied only when S > 1). std::nullopt when Ceres cannot compute it.
std::optional<std::vector<Eigen::MatrixXd>> inflated_covariance(ceres::Problem& problem,
                                                                const std::vector<ParameterBlock>& blocks,
                                                                double reduced_chi2, NullSpace null_space);

}  // namespace inswb::calib::detail
