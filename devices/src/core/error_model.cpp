#include <Eigen/LU>
#include <inswb/devices/device_profile.hpp>
#include <inswb/devices/error_model.hpp>

namespace inswb {

Eigen::Matrix3d TriadModel::forward_matrix() const {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  return sensitivity * (I + Eigen::Matrix3d(scale_factor.asDiagonal())) * (I + misalignment);
}

Eigen::Matrix3d TriadModel::correction_matrix() const { return forward_matrix().inverse(); }

Eigen::Vector3d apply(const TriadModel& model, const Eigen::Vector3d& x) {
  return model.forward_matrix() * x + model.bias;
}

Eigen::Vector3d correct(const TriadModel& model, const Eigen::Vector3d& u) {
  return model.correction_matrix() * (u - model.bias);
}

Eigen::Vector3d apply_increment(const TriadModel& model, const Eigen::Vector3d& dx, double dt_s) {
  return model.forward_matrix() * dx + model.bias * dt_s;
}

Eigen::Vector3d nominal_si(const TriadNominal& nominal, const Eigen::Vector3d& counts_s) {
  return (counts_s - nominal.offset_counts) / nominal.sensitivity;
}

}  // namespace inswb
