#pragma once
// The iXblue EVO-20M rate/position table (paper Table 2) and a table run: the IMU in a mounting
// fixture on the platter, the platter turning about the vertical table axis (docs/table.md).
//
// Frames: t, the platter: z_t up along the table axis, x_t towards the platter's zero mark.
// At table angle θ = 0, x_t points at the azimuth `zero_azimuth_rad` from north (towards east);
// a positive table rate turns the platter counter-clockwise seen from above (right hand about up).
//   C_b_n(θ) = R(up_n, θ) · C_t_n(0) · C_b_t,  up_n = (0, 0, −1) in NED.
#include <Eigen/Core>
#include <inswb/devices/motion.hpp>
#include <inswb/devices/options.hpp>
#include <string>
#include <vector>

namespace inswb::rotation_table {

/// EVO-20M limits (paper Table 2).
struct Evo20mSpec {
  double position_accuracy_rad = 4.84813681109536e-6;  // ±1 arcsec
  double max_wobble_rad = 4.84813681109536e-6;         // 1 arcsec
  double orthogonality_rad = 9.69627362219072e-6;      // 2 arcsec
  double max_rate_rad_s = 52.35987755982988;           // 3000 °/s
  double peak_accel_rad_s2 = 34.90658503988659;        // 2000 °/s²
  double bandwidth_hz = 100.0;
};

/// One signed axis of the body: 0 = x, 1 = y, 2 = z; sign ±1.
struct SignedAxis {
  int axis = 2;
  int sign = -1;
};
/// "x", "-z", ...; throws InputError for anything else.
SignedAxis parse_signed_axis(const std::string& word);

/// The fixture: C_b_t takes body vectors to the platter frame.
struct Mounting {
  Eigen::Matrix3d C_b_t = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();  // IMU level, x to zero mark
};
/// The body axis that points up along the table axis and the one that points at the zero mark.
/// Throws std::invalid_argument when they are the same axis.
Mounting mounting_from_axes(SignedAxis up, SignedAxis toward_zero);

/// C_t_n at table angle θ.
Eigen::Matrix3d C_t_n(double zero_azimuth_rad, double table_angle_rad);

struct TableSegment {
  enum class Kind { kStatic, kRate, kTurn };
  Kind kind = Kind::kStatic;
  double duration_s = 0.0;  // static: the hold; rate: time at the plateau rate
  double rate_rad_s = 0.0;  // rate: signed plateau rate; turn: |rate| of the turn
  double angle_rad = 0.0;   // turn: signed angle (±N·2π)
};

struct TableRun {
  Mounting mounting;
  double zero_azimuth_rad = 0.0;
  double start_angle_rad = 0.0;
  double accel_rad_s2 = 1.7453292519943295;  // 100 °/s² ramps
  std::vector<TableSegment> segments;
};

/// The run as a rotation-in-place Motion; throws std::invalid_argument beyond the table's limits.
Motion table_motion(const TableRun& run, const Evo20mSpec& spec = {});
/// Where the run exceeds the table's limits (ramp acceleration, rate), as table_motion would refuse it.
Validation validate(const TableRun& run, const Evo20mSpec& spec = {});

}  // namespace inswb::rotation_table
