#pragma once
// Private: whether a least-squares problem determines its parameters, for every calibration fit.
#include <ceres/ceres.h>

namespace inswb::calib::detail {

/// Beyond this the parameters are not all determined (a plan or a pose set that cannot separate them).
inline constexpr double kMaxConditionNumber = 1e8;

/// Condition number of the weighted Jacobian at the current parameters, its columns scaled to
/// unit norm so that the answer does not depend on the parameters' units. Only the first
/// `free_columns` columns count (the rest: parameter blocks held constant); −1: all of them.
double scaled_condition_number(ceres::Problem& problem, int free_columns = -1);

}  // namespace inswb::calib::detail
