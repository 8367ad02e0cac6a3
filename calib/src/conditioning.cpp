#include "conditioning.hpp"

#include <Eigen/SVD>

#include <cmath>

namespace inswb::calib::detail {

double scaled_condition_number(ceres::Problem& problem, int free_columns) {
  ceres::CRSMatrix J;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), nullptr, nullptr, nullptr, &J);
  const int cols = free_columns < 0 ? J.num_cols : free_columns;
  Eigen::MatrixXd Jd = Eigen::MatrixXd::Zero(J.num_rows, cols);
  for (int r = 0; r < J.num_rows; ++r)
    for (int k = J.rows[r]; k < J.rows[r + 1]; ++k)
      if (J.cols[k] < cols) Jd(r, J.cols[k]) = J.values[k];
  for (int c = 0; c < cols; ++c)
    if (const double n = Jd.col(c).norm(); n > 0) Jd.col(c) /= n;
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(Jd).singularValues();
  return sv(sv.size() - 1) > 0 ? sv(0) / sv(sv.size() - 1) : INFINITY;
}

}  // namespace inswb::calib::detail
