// Applying a calibration and the profile's nominal to a log (devices/calibration.hpp), each on a
// hand-computed case.
#include <gtest/gtest.h>

#include <cmath>
#include <inswb/devices/calibration.hpp>
#include <inswb/devices/error.hpp>

namespace inswb {
namespace {

ImuLog one_sample(const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel, Signal gyro_signal = Signal::kRate,
                  Signal accel_signal = Signal::kRate) {
  ImuLog log;
  log.source = "log.csv";
  log.t_ns = {0};
  for (int i = 0; i < 3; ++i) {
    log.channel[i] = {gyro[i]};
    log.channel[3 + i] = {accel[i]};
  }
  log.gyro_signal = gyro_signal;
  log.accel_signal = accel_signal;
  return log;
}

Eigen::Vector3d gyro_of(const ImuLog& l) { return {l.channel[0][0], l.channel[1][0], l.channel[2][0]}; }
Eigen::Vector3d accel_of(const ImuLog& l) { return {l.channel[3][0], l.channel[4][0], l.channel[5][0]}; }

TEST(Calibration, CorrectionIsKTimesOutputMinusBias) {
  TriadCalibration c;
  c.triad = Triad::kAccel;
  c.source = "accel_calibration.json";
  c.model.bias = Eigen::Vector3d(1, 1, 1);
  c.correction = Eigen::Vector3d(0.5, 0.5, 0.5).asDiagonal();
  ImuLog log = one_sample({0.1, 0.2, 0.3}, {3, 5, 7});
  apply_calibrations(log, {c});
  EXPECT_EQ(accel_of(log), Eigen::Vector3d(1, 2, 3));         // 0.5 · ((3, 5, 7) − 1)
  EXPECT_EQ(gyro_of(log), Eigen::Vector3d(0.1, 0.2, 0.3));    // the other triad untouched
  EXPECT_THROW(apply_calibrations(log, {c, c}), InputError);  // a second accelerometer calibration
}

TEST(Calibration, UnitsThatDoNotMatchTheCalibrationNameItsFile) {
  TriadCalibration c;
  c.triad = Triad::kGyro;
  c.source = "gyro_calibration.json";
  c.counts_input = true;
  ImuLog log = one_sample({1, 2, 3}, {0, 0, -9.8});
  try {
    apply_calibration(log, c);
    FAIL() << "counts calibration applied to SI rates";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "gyro_calibration.json");
  }
  ImuLog increments = one_sample({1, 2, 3}, {0, 0, -9.8}, Signal::kIncrement);
  c.counts_input = false;
  EXPECT_THROW(apply_calibration(increments, c), InputError);
}

TEST(Calibration, CountsBecomeNominalSiThroughTheProfileInBodyAxes) {
  // Sensor axes to body: x_b = y_s, y_b = x_s, z_b = −z_s. Offsets are stated in sensor axes.
  DeviceProfile p;
  p.C_s_b << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  p.accel.output = Signal::kCounts;
  p.accel.sensitivity = 100.0;
  p.accel.offset_counts = Eigen::Vector3d(10, 20, 30);
  // A sensor output u_s = (110, 220, 330) reads in body axes as (220, 110, −330).
  ImuLog log = one_sample({0, 0, 0}, {220, 110, -330}, Signal::kRate, Signal::kCounts);
  EXPECT_EQ(nominal_offset_b(p, Triad::kAccel), Eigen::Vector3d(20, 10, -30));
  counts_to_nominal_si(log, &p);
  // (u_s − o_s)/N = (1, 2, 3) in sensor axes → (2, 1, −3) in body axes.
  EXPECT_TRUE(accel_of(log).isApprox(Eigen::Vector3d(2, 1, -3), 1e-15)) << accel_of(log).transpose();
  EXPECT_EQ(log.accel_signal, Signal::kRate);
  ImuLog counts = one_sample({5, 5, 5}, {0, 0, 0}, Signal::kCounts);
  EXPECT_THROW(counts_to_nominal_si(counts, &p), InputError);  // the profile's gyros are not counts
  EXPECT_THROW(counts_to_nominal_si(counts, nullptr), InputError);
}

TEST(Calibration, SigmaSummariesCountOnlyTheFittedAngles) {
  TriadCalibration g;
  g.triad = Triad::kGyro;
  g.misalignment_sigma << 0, 1, 1, 1, 0, 1, 1, 1, 0;  // six angles of 1
  EXPECT_DOUBLE_EQ(g.misalignment_sigma_rms(), 1.0);
  TriadCalibration a;
  a.triad = Triad::kAccel;
  a.misalignment_sigma(1, 0) = 3.0;  // yx; zx and zy 0: RMS over three angles
  EXPECT_DOUBLE_EQ(a.misalignment_sigma_rms(), std::sqrt(3.0));
  a.bias_sigma = Eigen::Vector3d(300, 0, 0);  // counts at 100 counts per m/s²
  a.model.sensitivity = 100.0;
  EXPECT_DOUBLE_EQ(a.bias_sigma_rms_si(), std::sqrt(3.0));
}

}  // namespace
}  // namespace inswb
