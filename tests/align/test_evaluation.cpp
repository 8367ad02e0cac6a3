// Errors against a reference: the paper's statistics, yaw wrapped, a boresight shows as the mean.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <inswb/align/evaluation.hpp>
#include <inswb/align/pipeline.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/units.hpp>

#include "shared_data.hpp"

namespace inswb::align {
namespace {

using units::deg_to_rad;
using units::rad_to_deg;

TEST(Evaluation, ConstantBoresightIsTheMeanAndYawWrapsAcross180) {
  ReferenceAttitude ref;
  ref.t_s = {0.0};
  ref.euler_nb = {{deg_to_rad(0.3), deg_to_rad(-0.6), deg_to_rad(-179.9)}};
  std::vector<double> t;
  std::vector<EulerZyx> est;
  for (int k = 0; k < 100; ++k) {
    t.push_back(0.1 * k);
    // The truth plus a mounting offset of 0.32/−0.63 deg; yaw alternating between 179.95 and 179.85 deg.
    est.push_back({deg_to_rad(0.62), deg_to_rad(-1.23), deg_to_rad(k % 2 ? 179.85 : 179.95)});
  }
  const AttitudeErrors e = evaluate_attitude(t, est, ref);
  EXPECT_EQ(e.samples, 100u);
  EXPECT_NEAR(rad_to_deg(e.roll.mean_rad), 0.32, 1e-12);
  EXPECT_NEAR(rad_to_deg(e.roll.std_rad), 0.0, 1e-12);
  EXPECT_NEAR(rad_to_deg(e.roll.rmse_rad), 0.32, 1e-12);
  EXPECT_NEAR(rad_to_deg(e.pitch.max_rad), -0.63, 1e-12);  // signed, as the paper prints it
  // Yaw: 179.95 − (−179.9) wraps to −0.15, 179.85 − (−179.9) to −0.25; never ±359.8.
  EXPECT_NEAR(rad_to_deg(e.yaw.mean_rad), -0.20, 1e-9);
  EXPECT_NEAR(rad_to_deg(e.yaw.std_rad), 0.05, 1e-9);
  EXPECT_NEAR(rad_to_deg(e.yaw.max_rad), -0.25, 1e-9);
}

TEST(Evaluation, ReferenceIsInterpolatedAndReadFromCsv) {
  const auto dir = testsupport::temp_dir("reference");
  testsupport::write_text(dir / "ref.csv", "# from a reference INS\nt,roll,pitch,yaw\n0,0,0,170\n10,1,2,-170\n");
  const ReferenceAttitude ref = read_reference_attitude(dir / "ref.csv");
  ASSERT_EQ(ref.t_s.size(), 2u);
  // At t = 5 s the reference is (0.5, 1, 180): yaw interpolated across ±180 by its wrapped difference.
  const AttitudeErrors e =
      evaluate_attitude({5.0, 20.0}, {{deg_to_rad(0.5), deg_to_rad(1.0), deg_to_rad(-179.0)}, {0, 0, 0}}, ref);
  EXPECT_EQ(e.samples, 1u);  // t = 20 s is outside the reference
  EXPECT_NEAR(rad_to_deg(e.yaw.mean_rad), 1.0, 1e-9);
  EXPECT_NEAR(rad_to_deg(e.roll.mean_rad), 0.0, 1e-12);
  testsupport::write_text(dir / "bad.csv", "t,roll,pitch,yaw\n0,0,0,1\n0,0,x,1\n");
  try {
    read_reference_attitude(dir / "bad.csv");
    FAIL();
  } catch (const InputError& err) {
    EXPECT_THAT(err.what(), ::testing::HasSubstr("bad.csv:3:5: 'x' is not a finite number"));
  }
  testsupport::write_text(dir / "bad2.csv", "t,r,p,y\n");
  EXPECT_THROW(read_reference_attitude(dir / "bad2.csv"), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace inswb::align

namespace inswb::align {
namespace {

TEST(Evaluation, AlignmentHistoriesAgainstAReferenceInTheLogsClock) {
  AlignmentResult r;
  for (int k = 0; k < 3; ++k) {
    r.coarse.history.push_back({});
    r.coarse.history.back().t_s = k;
    r.coarse.history.back().euler_nb = {0.0, 0.0, 0.1 * k};
    r.fine.history.push_back({});
    r.fine.history.back().t_s = 10.0 + k;
    r.fine.history.back().euler_nb = {0.0, 0.0, 0.5};
  }
  ReferenceAttitude ref;
  ref.t_s = {100.0, 111.0};  // the log starts at t = 100 s in the reference's clock
  ref.euler_nb = {{0.0, 0.0, 0.4}, {0.0, 0.0, 0.4}};
  const ReferenceEvaluation e = evaluate(r, 100.0, ref);
  ASSERT_EQ(e.fine_errors.size(), 3u);
  EXPECT_NEAR(e.fine_errors[0].yaw_rad, 0.1, 1e-12);
  EXPECT_TRUE(std::isnan(e.fine_errors[2].yaw_rad));  // t = 112 s: past the reference
  EXPECT_EQ(e.fine.samples, 2u);
  EXPECT_TRUE(std::isnan(e.final_error.yaw_rad));  // the last fine epoch lies outside the reference
  EXPECT_NEAR(e.coarse_errors[1].yaw_rad, 0.1 - 0.4, 1e-12);
}

}  // namespace
}  // namespace inswb::align
