// Input resolution (devices/input_resolution.hpp): the words of the input options and a device
// profile become the readers' ReadOptions, and a site given by coordinates must name the receiver's
// fix within a metre. Every expected value is worked out by hand in the comment beside it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <inswb/devices/error.hpp>
#include <inswb/devices/input_resolution.hpp>
#include <inswb/devices/units.hpp>
#include <string>

namespace inswb {
namespace {

using ::testing::HasSubstr;

// A unit whose triads both output counts: 16.4 counts per deg/s (an MPU-6050 at ±2000 °/s) and
// 16384 counts per g (±2 g), its x and y axes swapped and z up: x_b = y_s, y_b = x_s, z_b = −z_s.
DeviceProfile counts_profile() {
  DeviceProfile p;
  p.gyro.output = p.accel.output = Signal::kCounts;
  p.gyro.sensitivity = 16.4 / units::kDegToRad;
  p.accel.sensitivity = 16384.0 / units::kStandardGravity;
  p.C_s_b << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  p.axes_declared = true;
  return p;
}

std::string error_of(const InputOptions& input, const DeviceProfile* profile = nullptr) {
  try {
    resolve_read_options(input, profile);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(InputResolution, ACountsProfileMakesCountsTheUnitsAndItsAxesTheMap) {
  const DeviceProfile p = counts_profile();
  const ReadOptions r = resolve_read_options(InputOptions{}, &p);
  EXPECT_EQ(r.gyro_unit, GyroUnit::kCounts);
  EXPECT_EQ(r.accel_unit, AccelUnit::kCounts);
  ASSERT_TRUE(r.C_s_b);
  // Sensor x (1, 0, 0) is body y; sensor z up is body z down.
  EXPECT_EQ(*r.C_s_b * Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(*r.C_s_b * Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, -1));
  EXPECT_FALSE(r.format);  // guessed from the file later
  // The sensitivity is not a read option: counts stay counts in the log, the nominal (calib's
  // nominal_si) scales them.
  InputOptions csv;
  csv.format = "csv";
  EXPECT_EQ(resolve_read_options(csv, &p).gyro_unit, GyroUnit::kCounts);
}

TEST(InputResolution, AUnitGivenOrAFormatWithItsOwnUnitsOverridesTheProfilesCounts) {
  const DeviceProfile p = counts_profile();
  InputOptions given;
  given.gyro_unit = "deg/s";
  const ReadOptions r = resolve_read_options(given, &p);
  EXPECT_EQ(r.gyro_unit, GyroUnit::kDegS);
  EXPECT_EQ(r.accel_unit, AccelUnit::kCounts);  // only the triad given
  for (const char* own : {"psins", "kfgins", "bin", "novatel", "rosbag"}) {
    InputOptions o;
    o.format = own;
    const ReadOptions f = resolve_read_options(o, &p);
    EXPECT_FALSE(f.gyro_unit) << own;
    EXPECT_FALSE(f.accel_unit) << own;
    EXPECT_TRUE(f.C_s_b) << own << ": the axes still apply";
  }
  for (const LogFormat f :
       {LogFormat::kPsins, LogFormat::kKfGins, LogFormat::kBinary, LogFormat::kNovatel, LogFormat::kRosbag})
    EXPECT_TRUE(format_carries_units(f)) << format_name(f);
  EXPECT_FALSE(format_carries_units(LogFormat::kCsv));
  EXPECT_FALSE(format_carries_units(LogFormat::kColumns));
}

TEST(InputResolution, AProfileInSiWithoutAxesChangesNothing) {
  DeviceProfile p;                         // rates in SI, no axes: the format's own axes apply (ROS REP-103)
  p.C_s_b = -Eigen::Matrix3d::Identity();  // not declared: ignored
  const ReadOptions r = resolve_read_options(InputOptions{}, &p);
  EXPECT_FALSE(r.C_s_b);
  EXPECT_FALSE(r.gyro_unit);
  EXPECT_FALSE(r.accel_unit);
}

TEST(InputResolution, TheWordsAndNumbersBecomeTypedOptions) {
  InputOptions o;
  o.format = "columns";
  o.columns = "t,ax,ay,az,_,gx,gy,gz";
  o.gyro_unit = "deg/h";
  o.accel_unit = "mg";
  o.time_unit = "ms";
  o.imu_type = "stim300";  // RAWIMUSX IMU Type 32 (NovAtel's table)
  o.topic = "/imu/data";
  o.rate_hz = 200.0;
  o.start_s = 1.5;
  o.end_s = 9.0;
  o.start_gps_s = 345600.0;
  o.end_gps_s = 345700.0;
  const ReadOptions r = resolve_read_options(o, nullptr);
  EXPECT_EQ(r.format, LogFormat::kColumns);
  EXPECT_EQ(r.columns.order, (std::vector<Field>{Field::kTime, Field::kAx, Field::kAy, Field::kAz, Field::kSkip,
                                                 Field::kGx, Field::kGy, Field::kGz}));
  EXPECT_EQ(r.gyro_unit, GyroUnit::kDegH);
  EXPECT_EQ(r.accel_unit, AccelUnit::kMg);
  EXPECT_EQ(r.time_unit, TimeUnit::kMilliseconds);
  EXPECT_EQ(r.novatel_imu, 32);
  EXPECT_EQ(r.topic, "/imu/data");
  EXPECT_EQ(r.rate_hz, 200.0);
  EXPECT_EQ(r.start_s, 1.5);
  EXPECT_EQ(r.end_s, 9.0);
  EXPECT_EQ(r.start_gps_s, 345600.0);
  EXPECT_EQ(r.end_gps_s, 345700.0);
  const ReadOptions none = resolve_read_options(InputOptions{}, nullptr);
  EXPECT_FALSE(none.format || none.gyro_unit || none.accel_unit || none.time_unit || none.novatel_imu || none.C_s_b);
  EXPECT_TRUE(none.topic.empty());
}

TEST(InputResolution, AWordNotKnownIsNamedWithTheValidOnes) {
  InputOptions o;
  o.format = "xlsx";
  EXPECT_EQ(error_of(o),
            "--format 'xlsx' is not one of: csv, columns, kfgins, psins, bin, novatel, rosbag, rosbag2, mcap");
  o = {};
  o.gyro_unit = "furlong/s";
  EXPECT_EQ(error_of(o), "gyro unit 'furlong/s' is not one of: rad/s, deg/s, deg/h, rad, deg, counts");
  o = {};
  o.imu_type = "hg9999";
  EXPECT_THAT(error_of(o), HasSubstr("hg9999"));
}

// The fix of a receiver on the equator at 100 m. One metre north there is 1 / (M + h) rad with the
// WGS84 meridian radius M(0) = a (1 − e²) = 6 378 137 · (1 − 0.00669437999014) = 6 335 439.327 m:
// 1 / 6 335 539.327 rad = 9.0435520e-6 deg.
constexpr double kDegPerMetreNorth = 9.0435520e-6;

SiteFix equator_fix() {
  SiteFix f;
  f.position = {0.0, units::deg_to_rad(10.0), 100.0};
  f.source = "rx.log";
  f.kind = "BESTPOS";
  f.fixes = 60;
  return f;
}

std::string reconcile_error(const SiteCoordinates& given) {
  try {
    reconcile_site(given, equator_fix());
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SiteReconciliation, HalfAMetreIsTheSameSiteAndTheFixIsTheAnswer) {
  const SiteCoordinates half{0.5 * kDegPerMetreNorth, 10.0, 100.4};
  const Geodetic g = reconcile_site(half, equator_fix());
  EXPECT_EQ(g.lat_rad, 0.0);  // the receiver's, not the coordinates'
  EXPECT_EQ(g.lon_rad, units::deg_to_rad(10.0));
  EXPECT_EQ(g.h_m, 100.0);
  // Nothing given: the fix alone. A latitude alone: longitude and height are not compared (10° of
  // longitude away from the longitude 0 that site_of would assume).
  EXPECT_EQ(reconcile_site(SiteCoordinates{}, equator_fix()).h_m, 100.0);
  EXPECT_EQ(reconcile_error(SiteCoordinates{0.9 * kDegPerMetreNorth, std::nullopt, std::nullopt}), "no error");
}

TEST(SiteReconciliation, TwoMetresIsRefusedNamingEachCoordinateThatDiffers) {
  EXPECT_EQ(
      reconcile_error(SiteCoordinates{2.0 * kDegPerMetreNorth, std::nullopt, std::nullopt}),
      "rx.log: the site of --site-from (BESTPOS) and --lat differs by 2.00 m; drop one of them or make them agree "
      "within 1 m");
  // 2 m up, and 1.5 m east: 1.5 m / (R_E(0) + h) = 1.5 / 6 378 237 rad = 1.3474518e-5 deg.
  EXPECT_EQ(reconcile_error(SiteCoordinates{0.0, 10.0 + 1.3474518e-5, 102.0}),
            "rx.log: the site of --site-from (BESTPOS) and --lon differs by 1.50 m; --height differs by 2.00 m; drop "
            "one of them or make them agree within 1 m");
}

TEST(SiteReconciliation, CoordinatesAloneAreCheckedAsBefore) {
  EXPECT_FALSE(site_of(SiteCoordinates{}));
  EXPECT_THAT(reconcile_error(SiteCoordinates{std::nullopt, 10.0, std::nullopt}),
              HasSubstr("--lon/--height need --lat"));
  const std::optional<Geodetic> g = site_of(SiteCoordinates{45.0, std::nullopt, std::nullopt});
  ASSERT_TRUE(g);
  EXPECT_EQ(g->lat_rad, units::deg_to_rad(45.0));
  EXPECT_EQ(g->lon_rad, 0.0);
  EXPECT_EQ(g->h_m, 0.0);
  try {
    site_of(SiteCoordinates{91.0, std::nullopt, std::nullopt});
    ADD_FAILURE() << "a latitude of 91 deg was taken";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--lat/--lon/--height"));
  }
}

}  // namespace
}  // namespace inswb
