// inswb::app::export_results and its pieces on hand-built noise.json and calibration files: the
// unit conversions, OpenVINS's intrinsics and the Gauss–Markov bias pinned by hand-computed cases,
// every format read back, inflation, bounded terms, refusals and no partial file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/LU>
#include <cmath>
#include <inswb/app/allan_output.hpp>
#include <inswb/app/export_formats.hpp>
#include <inswb/devices/error.hpp>
#include <nlohmann/json.hpp>

#include "shared_data.hpp"

namespace inswb::app {
namespace {
using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;
using testsupport::slurp;
using testsupport::temp_dir;
using testsupport::write_text;
namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;

json term(double value, const char* unit, bool identifiable = true, double hi = -1.0) {
  return {{"value", identifiable ? value : 0.0},
          {"lo", identifiable ? 0.9 * value : 0.0},
          {"hi", hi >= 0.0 ? hi : 1.1 * value},
          {"identifiable", identifiable},
          {"unit", unit},
          {"note", ""}};
}

json gyro_axis(double N, double B, double K) {
  return {{"terms",
           {{"white", term(N, "rad/s/sqrt(Hz)")},
            {"bias_instability", term(B, "rad/s")},
            {"random_walk", term(K, "rad/s^2/sqrt(Hz)")}}}};
}
json accel_axis(double N, double B, double K) {
  return {{"terms",
           {{"white", term(N, "m/s^2/sqrt(Hz)")},
            {"bias_instability", term(B, "m/s^2")},
            {"random_walk", term(K, "m/s^3/sqrt(Hz)")}}}};
}

// Gyro white 1e-3 rad/s/√Hz on x (the largest), an unresolved random walk on z bounded by 5e-5.
json hand_noise() {
  json axes = {{"gyro_x", gyro_axis(1e-3, 1e-6, 1e-6)},         {"gyro_y", gyro_axis(0.8e-3, 0.9e-6, 2e-6)},
               {"gyro_z", gyro_axis(0.9e-3, 0.5e-6, 1e-6)},     {"accel_x", accel_axis(1e-2, 1e-4, 1e-5)},
               {"accel_y", accel_axis(0.5e-2, 0.5e-4, 0.5e-5)}, {"accel_z", accel_axis(0.7e-2, 0.7e-4, 0.7e-5)}};
  axes["gyro_z"]["terms"]["random_walk"] = term(0.0, "rad/s^2/sqrt(Hz)", false, 5e-5);
  return {{"schema_version", 1}, {"sample_rate_hz", 200.0}, {"axes", axes}};
}

fs::path folder_with(const std::string& name, const json& noise) {
  const fs::path dir = temp_dir(name);
  write_text(dir / "noise.json", noise.dump(2));
  return dir;
}

json vec(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }
json mat(const Eigen::Matrix3d& m) {
  return {vec(m.row(0).transpose()), vec(m.row(1).transpose()), vec(m.row(2).transpose())};
}

// A calibration file as calibrate writes it (the keys load_calibration reads), K given by hand.
json calibration(const char* sensor, const Eigen::Vector3d& b, const Eigen::Vector3d& S, const Eigen::Matrix3d& M,
                 const Eigen::Matrix3d& K) {
  const bool accel = std::string(sensor) == "accelerometer";
  json sm = accel ? json{{"yx", 1e-5}, {"zx", 1e-5}, {"zy", 1e-5}} : mat(Eigen::Matrix3d::Constant(1e-5));
  json j = {{"schema_version", 1},
            {"sensor", sensor},
            {"input_unit", accel ? "m/s^2" : "rad/s"},
            {"bias", vec(b)},
            {"scale_factor", vec(S)},
            {"misalignment", mat(M)},
            {"correction_matrix", mat(K)},
            {"sigma",
             {{"bias", vec(Eigen::Vector3d(1e-4, 2e-4, 3e-4))},
              {"scale_factor", vec(Eigen::Vector3d(1e-5, 2e-5, 3e-5))},
              {"misalignment", sm}}}};
  if (accel) j["g_mps2"] = 9.79;
  return j;
}

// S = (0.01, 0, 0), M(1,0) = 0.001: F = (I+S)(I+M) = [[1.01,0,0],[0.001,1,0],[0,0,1]], K = F⁻¹.
json accel_hand() {
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero(), K;
  M(1, 0) = 0.001;
  K << 1 / 1.01, 0, 0, -0.001 / 1.01, 1, 0, 0, 0, 1;
  return calibration("accelerometer", Eigen::Vector3d(1e-3, -2e-3, 5e-4), Eigen::Vector3d(0.01, 0, 0), M, K);
}
// M(0,1) = a = 0.002 (the x sensor sees 0.2 % of y): K = [[1,-a,0],[0,1,0],[0,0,1]].
constexpr double kA = 0.002;
json gyro_hand() {
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero(), K;
  M(0, 1) = kA;
  K << 1, -kA, 0, 0, 1, 0, 0, 0, 1;
  return calibration("gyro", Eigen::Vector3d(1e-5, 0, -1e-5), Eigen::Vector3d::Zero(), M, K);
}

// OpenCV FileStorage's "%YAML:1.0" is not a directive yaml-cpp takes: read from the next line.
YAML::Node read_back(const fs::path& p) {
  std::string text = slurp(p);
  if (text.rfind("%YAML:1.0\n", 0) == 0) text = text.substr(10);
  return YAML::Load(text);
}
std::string line_of(const std::string& text, const std::string& key) {
  const auto at = text.find("\n" + key + ":");
  return at == std::string::npos ? "" : text.substr(at + 1, text.find('\n', at + 1) - at - 1);
}
Eigen::Matrix3d matrix(const YAML::Node& n) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) m(i, k) = n[i][k].as<double>();
  return m;
}

fs::path export_to(const fs::path& dir, ExportFormat f, double inflate = 1.0) {
  return export_results(dir, {f, inflate}, dir / (std::string(export_format_name(f)) + ".yaml"));
}

TEST(ExportUnits, KfGinsConvertsToItsOwnUnits) {
  const fs::path dir = folder_with("export_units", hand_noise());
  const YAML::Node y = read_back(export_to(dir, ExportFormat::kKfGins));
  // N = 1e-3 rad/s/√Hz · (180/π) · 60 = 3.437746770785 deg/√h; 1e-2 m/s²/√Hz · 60 = 0.6 m/s/√h.
  EXPECT_NEAR(y["imunoise"]["arw"][0].as<double>(), 3.437746770785, 1e-12);
  EXPECT_NEAR(y["imunoise"]["vrw"][2].as<double>(), 0.6, 1e-15);
  // σ = √(2 ln 2/π)/0.6173642831 B: gyro B = 1e-6 rad/s → 1.07599757304e-6 rad/s = 0.22193964 deg/h;
  // accel B = 1e-4 m/s² → 1.07599757304e-4 m/s² = 10.7599757304 mGal (1 mGal = 1e-5 m/s²).
  EXPECT_NEAR(y["imunoise"]["gbstd"][1].as<double>(), 1.07599757304e-6 * 180 / kPi * 3600, 1e-9);
  EXPECT_NEAR(y["imunoise"]["abstd"][0].as<double>(), 10.7599757304, 1e-8);
  // T = 2σ²/K²: gyro 2 (1.076e-6)² / (5e-5)² = 9.2613e-4 s, accel 2 (1.076e-4)² / (1e-5)² = 231.5 s: the shorter.
  const double sg = 1.07599757304e-6;
  EXPECT_NEAR(y["imunoise"]["corrtime"].as<double>(), 2 * sg * sg / (5e-5 * 5e-5) / 3600, 1e-15);
  EXPECT_EQ(y["imudatarate"].as<int>(), 200);
  EXPECT_THAT(line_of(slurp(dir / "kfgins.yaml"), "  corrtime"), HasSubstr("only bounds"));
}

TEST(ExportUnits, GaussMarkovConstantsAreTheAllanPeakAndTheFlickerFloor) {
  // The GM's Allan variance over σ² is (2x − 3 + 4e^−x − e^−2x)/x², x = τ/T (from R(u) = σ² e^−|u|/T);
  // its maximum by golden section, independent of the constant in the header.
  const auto avar = [](double x) { return (2 * x - 3 + 4 * std::exp(-x) - std::exp(-2 * x)) / (x * x); };
  double a = 0.5, b = 5.0;
  for (int i = 0; i < 200; ++i) {
    const double c = b - 0.618033988749895 * (b - a), d = a + 0.618033988749895 * (b - a);
    if (avar(c) > avar(d))
      b = d;
    else
      a = c;
  }
  EXPECT_NEAR(std::sqrt(avar(0.5 * (a + b))), kGaussMarkovPeakPerSigma, 1e-9);
  EXPECT_NEAR(0.5 * (a + b), 1.8926, 1e-4);
  EXPECT_NEAR(kFlickerFloorPerB, std::sqrt(2 * std::log(2.0) / kPi), 1e-10);
  // Small x: avar → (2/3) x, i.e. K² τ / 3 with K² = 2σ²/T: the random walk the match uses.
  EXPECT_NEAR(avar(1e-3) / 1e-3, 2.0 / 3.0, 1e-3);
  const GaussMarkov g = gauss_markov(1e-4, 1e-5);
  EXPECT_NEAR(2 * g.sigma * g.sigma / g.corr_time_s, 1e-10, 1e-22);
}

TEST(ExportIntrinsics, AccelerometerTaIsTheForwardMatrix) {
  const fs::path dir = folder_with("export_accel_intrinsics", hand_noise());
  write_text(dir / "accel_calibration.json", accel_hand().dump());
  const YAML::Node y = read_back(export_to(dir, ExportFormat::kOpenVins))["imu0"];
  Eigen::Matrix3d Ta;
  Ta << 1.01, 0, 0, 0.001, 1, 0, 0, 0, 1;  // T_a = D_a⁻¹ = K⁻¹ = (I+S)(I+M), by hand above
  EXPECT_LT((matrix(y["Ta"]) - Ta).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((matrix(y["R_IMUtoACC"]) - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(matrix(y["Tw"]), Eigen::Matrix3d::Identity());  // no gyro file
  EXPECT_EQ(matrix(y["Tg"]), Eigen::Matrix3d::Zero());
  EXPECT_EQ(y["model"].as<std::string>(), "kalibr");
}

TEST(ExportIntrinsics, GyroMisalignmentSplitsIntoARotationAndALowerTriangle) {
  const fs::path dir = folder_with("export_gyro_intrinsics", hand_noise());
  write_text(dir / "gyro_calibration.json", gyro_hand().dump());
  const YAML::Node y = read_back(export_to(dir, ExportFormat::kOpenVins))["imu0"];
  // K = [[1,−a],[0,1]] = R D with D lower: KᵀK = DᵀD gives d22 = √(1+a²), d21 = −a/√(1+a²),
  // d11 = 1/√(1+a²); T_w = D⁻¹ = [[√(1+a²),0],[a/√(1+a²),1/√(1+a²)]]; R = K D⁻¹ = rotation by
  // atan(a) about z, R_IMUtoGYRO = Rᵀ = [[c, s],[−s, c]].
  const double r = std::sqrt(1 + kA * kA), c = 1 / r, s = kA / r;
  Eigen::Matrix3d Tw, R_imu_gyro;
  Tw << r, 0, 0, kA / r, 1 / r, 0, 0, 0, 1;
  R_imu_gyro << c, s, 0, -s, c, 0, 0, 0, 1;
  EXPECT_LT((matrix(y["Tw"]) - Tw).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((matrix(y["R_IMUtoGYRO"]) - R_imu_gyro).cwiseAbs().maxCoeff(), 1e-15);
  // OpenVINS's correction R_GYROtoIMU Tw⁻¹ (measured − bias) is inswb's K (u − b).
  Eigen::Matrix3d K;
  K << 1, -kA, 0, 0, 1, 0, 0, 0, 1;
  EXPECT_LT((matrix(y["R_IMUtoGYRO"]).transpose() * matrix(y["Tw"]).inverse() - K).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(ExportIntrinsics, AnyCorrectionMatrixFactorsExactly) {
  Eigen::Matrix3d K;
  K << 1.002, -3e-3, 4e-4, 2e-3, 0.998, -1e-3, -5e-4, 7e-4, 1.0005;
  const OpenVinsTriad t = openvins_triad(K, "k");
  const Eigen::Matrix3d R = t.R_imu_to_sensor.transpose(), D = t.T.inverse();
  EXPECT_LT((R * D - K).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
  EXPECT_EQ(D(0, 1), 0.0);
  EXPECT_EQ(D(0, 2), 0.0);
  EXPECT_EQ(D(1, 2), 0.0);
  EXPECT_GT(D.diagonal().minCoeff(), 0.0);
  EXPECT_THROW(openvins_triad(-K, "k"), InputError);
}

TEST(ExportFormats, EveryFormatReadsBackTheConservativeAxis) {
  const fs::path dir = folder_with("export_formats", hand_noise());
  // Gyro: white 1e-3 (x), random walk the bound 5e-5 (z); accel: white 1e-2, random walk 1e-5 (x).
  const YAML::Node ov = read_back(export_to(dir, ExportFormat::kOpenVins))["imu0"];
  EXPECT_EQ(ov["gyroscope_noise_density"].as<double>(), 1e-3);
  EXPECT_EQ(ov["gyroscope_random_walk"].as<double>(), 5e-5);
  EXPECT_EQ(ov["accelerometer_noise_density"].as<double>(), 1e-2);
  EXPECT_EQ(ov["accelerometer_random_walk"].as<double>(), 1e-5);
  EXPECT_EQ(ov["update_rate"].as<double>(), 200.0);
  EXPECT_EQ(ov["time_offset"].as<double>(), 0.0);
  EXPECT_THAT(slurp(dir / "openvins.yaml"), HasSubstr("rostopic: \"/imu0\""));
  const YAML::Node vins = read_back(export_to(dir, ExportFormat::kVins));
  EXPECT_EQ(vins["gyr_n"].as<double>(), 1e-3);
  EXPECT_EQ(vins["gyr_w"].as<double>(), 5e-5);
  EXPECT_EQ(vins["acc_n"].as<double>(), 1e-2);
  EXPECT_EQ(vins["acc_w"].as<double>(), 1e-5);
  EXPECT_FALSE(vins["g_norm"].IsDefined());  // no accelerometer calibration
  const YAML::Node orb = read_back(export_to(dir, ExportFormat::kOrbSlam3));
  EXPECT_EQ(orb["IMU.NoiseGyro"].as<double>(), 1e-3);
  EXPECT_EQ(orb["IMU.GyroWalk"].as<double>(), 5e-5);
  EXPECT_EQ(orb["IMU.NoiseAcc"].as<double>(), 1e-2);
  EXPECT_EQ(orb["IMU.AccWalk"].as<double>(), 1e-5);
  EXPECT_EQ(orb["IMU.Frequency"].as<double>(), 200.0);
  const std::string orb_text = slurp(dir / "orbslam3.yaml");
  EXPECT_EQ(orb_text.rfind("%YAML:1.0\n", 0), 0u);
  // OpenCV reads "200" as an integer and ORB-SLAM3 wants a real: every number has its point.
  EXPECT_THAT(line_of(orb_text, "IMU.Frequency"), HasSubstr("200.0"));
  EXPECT_THAT(line_of(orb_text, "IMU.AccWalk"), HasSubstr("1.0e-05"));
  // The bounded random walk is marked beside its key, the resolved one not.
  EXPECT_THAT(line_of(orb_text, "IMU.GyroWalk"), HasSubstr("upper bound"));
  EXPECT_THAT(line_of(orb_text, "IMU.AccWalk"), Not(HasSubstr("upper bound")));
  EXPECT_THAT(line_of(slurp(dir / "vins.yaml"), "gyr_w"), HasSubstr("upper bound"));
  // Kalibr: the text imu.yaml is written from.
  const std::string k = slurp(export_to(dir, ExportFormat::kKalibr));
  const std::string body = kalibr_yaml(read_noise_terms(dir / "noise.json"));
  ASSERT_GE(k.size(), body.size());
  EXPECT_EQ(k.substr(k.size() - body.size()), body);
}

TEST(ExportFormats, CalibrationGoesWhereTheFormatHasAPlace) {
  const fs::path dir = folder_with("export_calibrations", hand_noise());
  write_text(dir / "accel_calibration.json", accel_hand().dump());
  write_text(dir / "gyro_calibration.json", gyro_hand().dump());
  EXPECT_EQ(read_back(export_to(dir, ExportFormat::kVins))["g_norm"].as<double>(), 9.79);
  const YAML::Node kf = read_back(export_to(dir, ExportFormat::kKfGins));
  // KF-GINS corrects (u − b)/(1 + s): b and the diagonal S in deg/h, mGal, ppm.
  EXPECT_NEAR(kf["initgyrbias"][0].as<double>(), 1e-5 * 180 / kPi * 3600, 1e-12);
  EXPECT_NEAR(kf["initaccbias"][1].as<double>(), -200.0, 1e-12);  // −2e-3 m/s² = −200 mGal
  EXPECT_NEAR(kf["initaccscale"][0].as<double>(), 1e4, 1e-9);     // 0.01 = 10000 ppm
  EXPECT_EQ(kf["initgyrscale"][1].as<double>(), 0.0);
  EXPECT_NEAR(kf["initbastd"][2].as<double>(), 30.0, 1e-12);         // σ 3e-4 m/s²
  EXPECT_NEAR(kf["imunoise"]["gsstd"][0].as<double>(), 30.0, 1e-9);  // the largest σ, 3e-5
  EXPECT_THAT(slurp(dir / "kfgins.yaml"), HasSubstr("no misalignment state"));
}

TEST(ExportInflate, MultipliesTheNoiseAndRecordsTheMeasuredValues) {
  const fs::path dir = folder_with("export_inflate", hand_noise());
  for (ExportFormat f :
       {ExportFormat::kOpenVins, ExportFormat::kVins, ExportFormat::kOrbSlam3, ExportFormat::kKalibr}) {
    const std::string text = slurp(export_to(dir, f, 10.0));
    EXPECT_THAT(text, HasSubstr("--inflate 10.0: the noise figures below are 10.0 x the measured ones")) << text;
    EXPECT_THAT(text, HasSubstr("gyro white 0.001 rad/s/sqrt(Hz), random walk 5.0e-05")) << text;
  }
  EXPECT_NEAR(read_back(dir / "vins.yaml")["gyr_n"].as<double>(), 1e-2, 1e-17);
  EXPECT_NEAR(read_back(dir / "kalibr.yaml")["gyroscope_random_walk"].as<double>(), 5e-4, 1e-18);
  const YAML::Node kf = read_back(export_to(dir, ExportFormat::kKfGins, 10.0));
  EXPECT_NEAR(kf["imunoise"]["arw"][0].as<double>(), 34.37746770785, 1e-10);
  // σ and K both ×10: T = 2σ²/K² unchanged.
  const double sg = 1.07599757304e-6;
  EXPECT_NEAR(kf["imunoise"]["corrtime"].as<double>(), 2 * sg * sg / (5e-5 * 5e-5) / 3600, 1e-15);
}

TEST(ExportRefusals, BadInputNamesTheFileAndTheKey) {
  const auto refused = [](const json& noise, const std::string& what) {
    const fs::path dir = folder_with("export_refused", noise);
    try {
      export_to(dir, ExportFormat::kVins);
      ADD_FAILURE() << "accepted: " << what;
    } catch (const InputError& e) {
      EXPECT_THAT(e.file(), HasSubstr("noise.json"));
      EXPECT_THAT(e.reason(), HasSubstr(what));
    }
    EXPECT_FALSE(fs::exists(dir / "vins.yaml"));
  };
  json n = hand_noise();
  n["axes"]["gyro_y"]["terms"]["white"].erase("hi");
  refused(n, "'axes.gyro_y.terms.white.hi' is missing");
  n = hand_noise();
  n["axes"]["accel_z"]["terms"]["random_walk"]["unit"] = "ug/rt-h";
  refused(n, "'axes.accel_z.terms.random_walk.unit' must be \"m/s^3/sqrt(Hz)\"");
  n = hand_noise();
  n["schema_version"] = 2;
  refused(n, "'schema_version' must be 1");
  n = hand_noise();
  n["axes"]["gyro_x"]["terms"]["white"]["value"] = "big";
  refused(n, "'axes.gyro_x.terms.white.value' must be a number");
  n = hand_noise();
  n["axes"]["mag_x"] = n["axes"]["gyro_x"];
  refused(n, "'axes.mag_x' is not an axis");
  n = hand_noise();
  n.erase("sample_rate_hz");
  refused(n, "'sample_rate_hz' is missing");
  n = hand_noise();
  for (const char* a : {"accel_x", "accel_y", "accel_z"}) n["axes"].erase(a);
  refused(n, "has no accel axes");
}

TEST(ExportRefusals, OptionsAndOutputs) {
  const fs::path dir = folder_with("export_refused_options", hand_noise());
  EXPECT_THROW(parse_export_format("rovio"), InputError);
  EXPECT_EQ(parse_export_format("orbslam3"), ExportFormat::kOrbSlam3);
  for (double k : {0.5, 0.0, -2.0, std::nan(""), HUGE_VAL})
    EXPECT_THROW(export_results(dir, {ExportFormat::kVins, k}, dir / "x.yaml"), InputError) << k;
  EXPECT_THROW(export_results(dir, {}, dir), InputError);                                  // a folder
  EXPECT_THROW(export_results(dir, {}, dir / "noise.json"), InputError);                   // an input
  EXPECT_THROW(export_results(dir, {}, dir / "no/such/folder/x.yaml"), InputError);        // unwritable
  EXPECT_THROW(export_results(temp_dir("export_empty"), {}, dir / "x.yaml"), InputError);  // no noise.json
  // Nothing left behind by any of them: noise.json alone, no temporary file.
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"noise.json"});
  // A malformed calibration beside a good noise.json is refused too, writing nothing.
  write_text(dir / "gyro_calibration.json", "{\"schema_version\": 1}");
  EXPECT_THROW(export_results(dir, {ExportFormat::kOpenVins, 1.0}, dir / "x.yaml"), InputError);
  EXPECT_FALSE(fs::exists(dir / "x.yaml"));
}

}  // namespace
}  // namespace inswb::app
