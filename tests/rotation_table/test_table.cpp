// Table geometry pinned by hand-computed cases, and a simulated run against its plan.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <inswb/devices/error.hpp>
#include <inswb/devices/simulator.hpp>
#include <inswb/devices/units.hpp>
#include <inswb/rotation_table/table.hpp>

#include "scenario_builder.hpp"

namespace inswb::rotation_table {
namespace {

using units::deg_to_rad;

TEST(Table, LevelMountingAtZeroFacesTheZeroAzimuth) {
  // Default fixture (body −z up, x at the zero mark), zero mark due east: body x is east and
  // body z is down, so C_b_n is yaw 90°.
  const Eigen::Matrix3d C = C_t_n(deg_to_rad(90.0), 0.0) * Mounting{}.C_b_t;
  EXPECT_LT((C * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  EXPECT_LT((C * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
}

TEST(Table, PositiveTableAngleIsCounterClockwiseFromAbove) {
  // x_t starts north; after +90° counter-clockwise (seen from above) it points west = (0, −1, 0).
  const Eigen::Matrix3d C = C_t_n(0.0, deg_to_rad(90.0));
  EXPECT_LT((C * Eigen::Vector3d::UnitX() - Eigen::Vector3d(0, -1, 0)).norm(), 1e-15);
  EXPECT_LT((C * Eigen::Vector3d::UnitZ() - Eigen::Vector3d(0, 0, -1)).norm(), 1e-15);
}

TEST(Table, MountingFromAxesIsAProperRotation) {
  const Mounting m = mounting_from_axes(parse_signed_axis("x"), parse_signed_axis("-y"));
  EXPECT_NEAR(m.C_b_t.determinant(), 1.0, 1e-15);
  EXPECT_EQ(m.C_b_t * Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ());  // body x along the table axis
  EXPECT_THROW(mounting_from_axes(parse_signed_axis("z"), parse_signed_axis("-z")), std::invalid_argument);
  EXPECT_THROW(parse_signed_axis("w"), InputError);
}

TEST(Table, PlateauRateAppearsOnTheAxisAlongTheTable) {
  // Body x up along the table axis; a +10°/s plateau is sensed as +10°/s on gx (plus Earth rate).
  TableRun run;
  run.mounting = mounting_from_axes(parse_signed_axis("x"), parse_signed_axis("y"));
  run.segments = {{TableSegment::Kind::kStatic, 1.0, 0.0, 0.0},
                  {TableSegment::Kind::kRate, 4.0, deg_to_rad(10.0), 0.0}};
  const auto sim =
      simulate(testsupport::ScenarioBuilder().at_rate_hz(100).at_site_deg(45.0).moving(table_motion(run)).config());
  const double up_earth = 7.292115e-5 * std::sin(deg_to_rad(45.0));  // Earth rate along up
  const std::size_t k = 100 + 50 + 200;                              // inside the plateau (1 s hold + 0.1 s ramp + 2 s)
  EXPECT_NEAR(sim.log[Channel::kGx][k], deg_to_rad(10.0) + up_earth, 1e-12);
  EXPECT_THROW(table_motion(TableRun{run.mounting, 0, 0, 0, {}}), std::invalid_argument);
  EXPECT_FALSE(validate(run));
  run.segments[1].rate_rad_s = deg_to_rad(3001.0);
  EXPECT_EQ(validate(run)->option, "rate_rad_s");
  EXPECT_THROW(table_motion(run), std::invalid_argument);
}

}  // namespace
}  // namespace inswb::rotation_table
