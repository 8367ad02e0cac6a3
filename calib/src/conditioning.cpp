#include "conditioning.hpp"

#include <Eigen/SVD>
#include <cmath>

#include "solver_options.hpp"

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

namespace inswb::calib::detail {

ceres::Solver::Options calibration_solver_options() {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 200;
  so.function_tolerance = so.gradient_tolerance = so.parameter_tolerance = 1e-15;
  so.logging_type = ceres::SILENT;
  return so;
}

ceres::Solver::Options noise_fit_solver_options() {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 500;
  so.function_tolerance = so.parameter_tolerance = 1e-12;
  so.logging_type = ceres::SILENT;
  return so;
}

}  // namespace inswb::calib::detail
