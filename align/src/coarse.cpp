#include <inswb/align/coarse.hpp>

#include <Eigen/Geometry>

#include <stdexcept>

namespace inswb::align {

CoarseSolution coarse_align(const Eigen::Vector3d& f_ib_b, const Eigen::Vector3d& omega_ib_b) {
  const double f_norm = f_ib_b.norm();
  if (!(f_norm > 0.0)) throw std::invalid_argument("coarse_align: zero specific force");
  const Eigen::Vector3d d_b = -f_ib_b / f_norm;                 // down, resolved in b
  const Eigen::Vector3d east = d_b.cross(omega_ib_b);           // Ω cos L · east
  const double e_norm = east.norm();
  if (!(e_norm > 0.0)) throw std::invalid_argument("coarse_align: f and omega are parallel (pole, or no Earth rate)");
  const Eigen::Vector3d e_b = east / e_norm;
  const Eigen::Vector3d n_b = e_b.cross(d_b);
  CoarseSolution s;
  s.C_b_n.row(0) = n_b.transpose();
  s.C_b_n.row(1) = e_b.transpose();
  s.C_b_n.row(2) = d_b.transpose();
  s.euler_nb = euler_from_C_b_n(s.C_b_n);
  s.heading_leverage = omega_ib_b.norm() > 0.0 ? e_norm / omega_ib_b.norm() : 0.0;
  return s;
}

}  // namespace inswb::align
