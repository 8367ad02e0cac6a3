#include "fit_covariance.hpp"

#include <algorithm>
#include <utility>

namespace inswb::calib::detail {

double reduced_chi_square(double final_cost, double residuals, double free_parameters) {
  const double dof = residuals - free_parameters;
  return dof > 0 ? 2.0 * final_cost / dof : 0.0;
}

std::optional<std::vector<Eigen::MatrixXd>> inflated_covariance(ceres::Problem& problem,
                                                                const std::vector<ParameterBlock>& blocks,
                                                                double reduced_chi2, NullSpace null_space) {
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  if (null_space == NullSpace::kDrop) co.null_space_rank = -1;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (const ParameterBlock& b : blocks) pairs.emplace_back(b.values, b.values);
  if (!cov.Compute(pairs, &problem)) return std::nullopt;
  const double inflate = std::max(1.0, reduced_chi2);
  std::vector<Eigen::MatrixXd> out;
  for (const ParameterBlock& b : blocks) {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> C(b.size, b.size);  // Ceres' layout
    if (!cov.GetCovarianceBlock(b.values, b.values, C.data())) return std::nullopt;
    out.emplace_back(C * inflate);
  }
  return out;
}

}  // namespace inswb::calib::detail
