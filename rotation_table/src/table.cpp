#include <Eigen/Geometry>
#include <cmath>
#include <inswb/devices/error.hpp>
#include <inswb/devices/frames.hpp>
#include <inswb/rotation_table/table.hpp>
#include <stdexcept>

namespace inswb::rotation_table {
namespace {
const Eigen::Vector3d kUpN(0.0, 0.0, -1.0);
}

SignedAxis parse_signed_axis(const std::string& word) {
  const bool neg = !word.empty() && word[0] == '-';
  const std::string a = (neg || (!word.empty() && word[0] == '+')) ? word.substr(1) : word;
  if (a.size() == 1 && a[0] >= 'x' && a[0] <= 'z') return {a[0] - 'x', neg ? -1 : 1};
  throw InputError("axis '" + word + "' is not one of x, y, z, -x, -y, -z");
}

Mounting mounting_from_axes(SignedAxis up, SignedAxis toward_zero) {
  if (up.axis == toward_zero.axis) throw std::invalid_argument("mounting: the up and zero-mark axes must differ");
  // Rows of C_b_t are the platter axes in b: z_t = up, x_t = toward_zero, y_t = z_t × x_t.
  Eigen::Vector3d z_t_b = Eigen::Vector3d::Zero(), x_t_b = Eigen::Vector3d::Zero();
  z_t_b[up.axis] = up.sign;
  x_t_b[toward_zero.axis] = toward_zero.sign;
  Mounting m;
  m.C_b_t.row(0) = x_t_b.transpose();
  m.C_b_t.row(1) = z_t_b.cross(x_t_b).transpose();
  m.C_b_t.row(2) = z_t_b.transpose();
  return m;
}

Eigen::Matrix3d C_t_n(double zero_azimuth_rad, double table_angle_rad) {
  Eigen::Matrix3d C0;  // columns: x_t, y_t, z_t in NED at θ = 0
  const double ca = std::cos(zero_azimuth_rad), sa = std::sin(zero_azimuth_rad);
  C0.col(0) = Eigen::Vector3d(ca, sa, 0.0);
  C0.col(2) = kUpN;
  C0.col(1) = kUpN.cross(C0.col(0));
  return rotation_about(kUpN, table_angle_rad) * C0;
}

Validation validate(const TableRun& run, const Evo20mSpec& spec) {
  if (!(run.accel_rad_s2 > 0.0 && run.accel_rad_s2 <= spec.peak_accel_rad_s2 * (1 + 1e-12)))
    return OptionProblem{"accel_rad_s2", "ramp acceleration must lie in (0, 2000] deg/s^2 (EVO-20M peak)"};
  for (const auto& s : run.segments)
    if (s.kind != TableSegment::Kind::kStatic && !(std::abs(s.rate_rad_s) <= spec.max_rate_rad_s * (1 + 1e-12)))
      return OptionProblem{"rate_rad_s", "rate beyond the EVO-20M maximum of 3000 deg/s"};
  return std::nullopt;
}

Motion table_motion(const TableRun& run, const Evo20mSpec& spec) {
  if (const Validation p = validate(run, spec)) throw std::invalid_argument("table: " + p->reason);
  Motion m;
  m.C_b_n0 = C_t_n(run.zero_azimuth_rad, run.start_angle_rad) * run.mounting.C_b_t;
  for (const auto& s : run.segments) {
    MotionSegment seg;
    seg.axis_n = kUpN;
    seg.accel_rad_s2 = run.accel_rad_s2;
    switch (s.kind) {
      case TableSegment::Kind::kStatic:
        seg.kind = MotionSegment::Kind::kHold;
        seg.duration_s = s.duration_s;
        break;
      case TableSegment::Kind::kRate:
        seg.kind = MotionSegment::Kind::kSpin;
        seg.rate_rad_s = s.rate_rad_s;
        seg.duration_s = s.duration_s;
        break;
      case TableSegment::Kind::kTurn:
        seg.kind = MotionSegment::Kind::kRotate;
        seg.angle_rad = s.angle_rad;
        seg.rate_rad_s = std::abs(s.rate_rad_s);
        break;
    }
    m.segments.push_back(seg);
  }
  return m;
}

}  // namespace inswb::rotation_table
