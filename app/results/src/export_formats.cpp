// The files of `inswb export` (docs/exports.md). Each tool's keys are cited beside their writer;
// every value is the continuous-time figure of noise.json's conservative axis (no tool here wants
// a discrete σ but VINS, whose comment says what its equations imply).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <inswb/app/allan_output.hpp>
#include <inswb/app/export_formats.hpp>
#include <inswb/app/json_io.hpp>
#include <inswb/app/result_files.hpp>
#include <inswb/devices/atomic_file.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/units.hpp>

namespace inswb::app {
namespace {
namespace fs = std::filesystem;

const std::pair<const char*, ExportFormat> kFormats[] = {{"openvins", ExportFormat::kOpenVins},
                                                         {"vins", ExportFormat::kVins},
                                                         {"orbslam3", ExportFormat::kOrbSlam3},
                                                         {"kfgins", ExportFormat::kKfGins},
                                                         {"kalibr", ExportFormat::kKalibr}};

// Shortest round trip with a '.' in the mantissa: OpenCV's FileStorage reads "200" as an integer
// (ORB-SLAM3 then refuses it) and YAML 1.1 readers read "1e-05" as a string.
std::string real(double v) {
  if (v == 0.0) v = 0.0;  // no "-0.0"
  char buf[40];
  std::string s(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
  if (s.find('.') == std::string::npos) s.insert(std::min(s.find('e'), s.size()), ".0");
  return s;
}

std::string triple(double v) { return "[" + real(v) + ", " + real(v) + ", " + real(v) + "]"; }
std::string triple(const Eigen::Vector3d& v) { return "[" + real(v[0]) + ", " + real(v[1]) + ", " + real(v[2]) + "]"; }

const char* bounded(bool b) { return b ? " (upper bound: not resolved by the log)" : ""; }

// "key: value" with its comment aligned.
std::string kv(const std::string& indent, const std::string& key, const std::string& value,
               const std::string& comment = "") {
  std::string s = indent + key + ": " + value;
  if (!comment.empty()) {
    s.resize(std::max<std::size_t>(s.size() + 2, 44), ' ');
    s += "# " + comment;
  }
  return s + "\n";
}

std::string matrix_rows(const std::string& indent, const Eigen::Matrix3d& m) {
  std::string s;
  for (int i = 0; i < 3; ++i) s += indent + "- " + triple(Eigen::Vector3d(m.row(i).transpose())) + "\n";
  return s;
}

struct Inputs {
  ExportNoise noise, measured;  // inflated, and as noise.json has it
  calib::AllanResult terms;     // inflated, for imu.yaml
  ExportCalibrations cal;
  double inflate = 1.0;
  fs::path noise_file;
};

std::string header(const Inputs& in, const nlohmann::json& prov, ExportFormat f, const std::string& what) {
  std::string title = std::string("export --to ") + export_format_name(f) + " --inflate " + real(in.inflate);
  std::string s = provenance_comment_lines(prov, title) + "# " + what + "\n";
  const ExportNoise& m = in.measured;
  s += "# Continuous-time figures of noise.json, the largest of each triad's three axes (log rate " +
       real(m.sample_rate_hz) + " Hz).\n";
  s += "# --inflate " + real(in.inflate) + ": the noise figures below are " + real(in.inflate) +
       " x the measured ones, which are (SI):\n";
  s += "#   gyro white " + real(m.gyro.white) + " rad/s/sqrt(Hz), random walk " + real(m.gyro.random_walk) +
       " rad/s^2/sqrt(Hz), bias instability " + real(m.gyro.bias_instability) + " rad/s\n";
  s += "#   accel white " + real(m.accel.white) + " m/s^2/sqrt(Hz), random walk " + real(m.accel.random_walk) +
       " m/s^3/sqrt(Hz), bias instability " + real(m.accel.bias_instability) + " m/s^2\n";
  return s;
}

// OpenVINS config/*/kalibr_imu_chain.yaml (rpng/open_vins): the noise keys read in
// ov_msckf/src/core/VioManagerOptions.h, which also reads Tw, Ta, R_IMUtoGYRO, R_IMUtoACC and Tg
// and takes Dw = Tw⁻¹, Da = Ta⁻¹ (docs/propagation-analytical.dox, "IMU Intrinsic Models").
std::string openvins_triad_text(const std::optional<TriadCalibration>& c, const char* t_key, const char* r_key,
                                const char* file) {
  OpenVinsTriad t;
  std::string note = std::string("identity: no ") + file + " in the folder";
  if (c) {
    // A counts calibration maps raw counts; the filter's input is the counts over the nominal N.
    t = openvins_triad(c->correction * c->model.sensitivity, c->source);
    note = std::string("from ") + file +
           (c->counts_input ? " (for an input of raw counts / " + real(c->model.sensitivity) + ")" : "");
  }
  return "  " + std::string(t_key) + ":   # " + note + "\n" + matrix_rows("    ", t.T) + "  " + r_key + ":\n" +
         matrix_rows("    ", t.R_imu_to_sensor);
}

std::string openvins(const Inputs& in) {
  const ExportNoise& n = in.noise;
  std::string s = "imu0:\n  T_i_b:   # the IMU is its own body frame\n";
  for (const char* row : {"1.0, 0.0, 0.0, 0.0", "0.0, 1.0, 0.0, 0.0", "0.0, 0.0, 1.0, 0.0", "0.0, 0.0, 0.0, 1.0"})
    s += std::string("    - [") + row + "]\n";
  s += kv("  ", "accelerometer_noise_density", real(n.accel.white),
          std::string("[m/s^2/sqrt(Hz)] white noise") + bounded(n.accel.white_bounded));
  s += kv("  ", "accelerometer_random_walk", real(n.accel.random_walk),
          std::string("[m/s^3/sqrt(Hz)] bias random walk") + bounded(n.accel.random_walk_bounded));
  s += kv("  ", "gyroscope_noise_density", real(n.gyro.white),
          std::string("[rad/s/sqrt(Hz)] white noise") + bounded(n.gyro.white_bounded));
  s += kv("  ", "gyroscope_random_walk", real(n.gyro.random_walk),
          std::string("[rad/s^2/sqrt(Hz)] bias random walk") + bounded(n.gyro.random_walk_bounded));
  s += kv("  ", "rostopic", "\"/imu0\"", "PLACEHOLDER: set the IMU topic of your bag or driver");
  s += kv("  ", "time_offset", "0.0", "[s] camera-IMU offset: not measured by inswb");
  s += kv("  ", "update_rate", real(n.sample_rate_hz), "[Hz] the log's rate");
  s += kv("  ", "model", "\"kalibr\"", "D lower triangular, the gyro frame rotated (\"calibrated\": held fixed)");
  s += "  # true = R_SENSORtoIMU (T^-1 (measured - bias)): T = (R^T K)^-1 from inswb's x = K (u - b).\n";
  s += openvins_triad_text(in.cal.gyro, "Tw", "R_IMUtoGYRO", files::kGyroCalibration);
  s += openvins_triad_text(in.cal.accel, "Ta", "R_IMUtoACC", files::kAccelCalibration);
  s += "  Tg:   # gravity sensitivity of the gyro: inswb models none\n" + matrix_rows("    ", Eigen::Matrix3d::Zero());
  s += "# Not mapped: the calibration's biases (OpenVINS estimates them online from its static\n"
       "# initialization). A log corrected by `inswb apply` is already free of bias, scale factor and\n"
       "# misalignment: with such a log set Tw and Ta to identity, or the correction is applied twice.\n";
  return s;
}

// VINS-Fusion config/euroc/euroc_mono_imu_config.yaml (HKUST-Aerial-Robotics/VINS-Fusion):
// acc_n, gyr_n, acc_w, gyr_w, g_norm.
std::string vins(const Inputs& in) {
  const ExportNoise& n = in.noise;
  const double f = n.sample_rate_hz;
  std::string s =
      "# VINS's preintegration (vins_estimator/src/factor/integration_base.h) adds 0.5 acc_n^2 dt^2 per sample\n"
      "# to the velocity and acc_w^2 dt^2 to the bias, so its equations treat these as per-sample sigmas;\n"
      "# the values consistent with them at this rate would be N sqrt(2 rate) and K sqrt(rate):\n#   acc_n " +
      real(n.accel.white * std::sqrt(2.0 * f)) + ", gyr_n " + real(n.gyro.white * std::sqrt(2.0 * f)) + ", acc_w " +
      real(n.accel.random_walk * std::sqrt(f)) + ", gyr_w " + real(n.gyro.random_walk * std::sqrt(f)) +
      ".\n# The keys keep the continuous-time densities, as imu.yaml; docs/exports.md says more.\n";
  s += kv("", "acc_n", real(n.accel.white),
          std::string("[m/s^2/sqrt(Hz)] white noise") + bounded(n.accel.white_bounded));
  s += kv("", "gyr_n", real(n.gyro.white), std::string("[rad/s/sqrt(Hz)] white noise") + bounded(n.gyro.white_bounded));
  s += kv("", "acc_w", real(n.accel.random_walk),
          std::string("[m/s^3/sqrt(Hz)] bias random walk") + bounded(n.accel.random_walk_bounded));
  s += kv("", "gyr_w", real(n.gyro.random_walk),
          std::string("[rad/s^2/sqrt(Hz)] bias random walk") + bounded(n.gyro.random_walk_bounded));
  if (in.cal.accel_g_mps2)
    s += kv("", "g_norm", real(*in.cal.accel_g_mps2), "[m/s^2] accel_calibration.json's gravity: set your site's");
  else
    s += "# g_norm: not written: no accelerometer calibration in the folder records a gravity.\n";
  return s;
}

// ORB-SLAM3 Examples/Monocular-Inertial/EuRoC.yaml (UZ-SLAMLab/ORB_SLAM3): densities, which
// Tracking.cc discretizes itself with IMU.Frequency (Ng·√f, Ngw/√f).
std::string orbslam3(const Inputs& in) {
  const ExportNoise& n = in.noise;
  std::string s;
  s += kv("", "IMU.NoiseGyro", real(n.gyro.white),
          std::string("[rad/s/sqrt(Hz)] white noise") + bounded(n.gyro.white_bounded));
  s += kv("", "IMU.NoiseAcc", real(n.accel.white),
          std::string("[m/s^2/sqrt(Hz)] white noise") + bounded(n.accel.white_bounded));
  s += kv("", "IMU.GyroWalk", real(n.gyro.random_walk),
          std::string("[rad/s^2/sqrt(Hz)] bias random walk") + bounded(n.gyro.random_walk_bounded));
  s += kv("", "IMU.AccWalk", real(n.accel.random_walk),
          std::string("[m/s^3/sqrt(Hz)] bias random walk") + bounded(n.accel.random_walk_bounded));
  s += kv("", "IMU.Frequency", real(n.sample_rate_hz), "[Hz] the log's rate");
  s += "# ORB-SLAM3 has no key for scale factors or misalignment: correct the log with `inswb apply`.\n";
  return s;
}

std::string kalibr(const Inputs& in) { return kalibr_yaml(in.terms); }  // the very text of imu.yaml

// KF-GINS dataset/kf-gins.yaml (i2Nav-WHU/KF-GINS), in the units src/kf_gins.cpp converts from:
// arw deg/sqrt(h), vrw m/s/sqrt(h), gbstd deg/h, abstd mGal, gsstd/asstd ppm, corrtime h; one
// corrtime for all its Gauss-Markov states (src/kf-gins/gi_engine.cpp: Qc = 2 sigma^2 / T).
std::string kfgins(const Inputs& in) {
  const ExportNoise& n = in.noise;
  const GaussMarkov g = gauss_markov(n.gyro.bias_instability, n.gyro.random_walk);
  const GaussMarkov a = gauss_markov(n.accel.bias_instability, n.accel.random_walk);
  // The shorter T: each triad keeps sigma = 1.076 B and gets a driving noise 2 sigma^2/T >= K^2.
  const double T_s = std::min(g.corr_time_s > 0.0 ? g.corr_time_s : a.corr_time_s,
                              a.corr_time_s > 0.0 ? a.corr_time_s : g.corr_time_s);
  if (!(T_s > 0.0))
    throw InputError(in.noise_file.string(), 0, 0, "random walk 0 on both triads: no Gauss-Markov correlation time");
  const bool any_bound = n.gyro.random_walk_bounded || n.accel.random_walk_bounded || n.gyro.bias_instability_bounded ||
                         n.accel.bias_instability_bounded;
  const long rate = std::lround(n.sample_rate_hz);
  std::string s =
      "# Gauss-Markov bias: sigma = 0.6643 B / 0.6174 = 1.076 B (its Allan peak on the flicker floor) and\n"
      "# T = 2 sigma^2 / K^2 (its short-tau random walk = K), IEEE 952-1997 Annex C; the shorter T of the\n"
      "# two triads, so that the other's driving noise exceeds its K^2. A K the log only bounds makes T a\n"
      "# lower bound (faster wander: conservative).\n";
  s += kv("", "imudatarate", std::to_string(rate),
          std::abs(rate - n.sample_rate_hz) > 1e-6
              ? "[Hz] the log's " + real(n.sample_rate_hz) + " Hz: KF-GINS reads an integer"
              : "[Hz] the log's rate");
  const auto sf_sigma = [](const std::optional<TriadCalibration>& c) {
    return c ? c->scale_factor_sigma.maxCoeff() : 0.0;
  };
  s += "imunoise:\n";
  s += kv("  ", "arw", triple(units::rad_s_rthz_to_deg_rth(n.gyro.white)),
          std::string("[deg/sqrt(hr)]") + bounded(n.gyro.white_bounded));
  s += kv("  ", "vrw", triple(units::mps2_rthz_to_mps_rth(n.accel.white)),
          std::string("[m/s/sqrt(hr)]") + bounded(n.accel.white_bounded));
  s += kv("  ", "gbstd", triple(units::rad_s_to_deg_h(g.sigma)),
          std::string("[deg/hr]") + bounded(n.gyro.bias_instability_bounded));
  s += kv("  ", "abstd", triple(a.sigma * 1e5),
          std::string("[mGal] 1 mGal = 1e-5 m/s^2") + bounded(n.accel.bias_instability_bounded));
  const char* no_cal = "[ppm] 0: no calibration, scale factors not estimated";
  s += kv("  ", "gsstd", triple(sf_sigma(in.cal.gyro) * 1e6), in.cal.gyro ? "[ppm] the calibration's 1 sigma" : no_cal);
  s += kv("  ", "asstd", triple(sf_sigma(in.cal.accel) * 1e6),
          in.cal.accel ? "[ppm] the calibration's 1 sigma" : no_cal);
  s += kv("  ", "corrtime", real(T_s / units::kSecondsPerHour),
          any_bound ? "[hr] from terms the log only bounds (see above)" : "[hr]");
  // KF-GINS corrects (u - b) / (1 + s) per axis (gi_engine.cpp imuCompensate): inswb's b and diag S.
  const auto init = [&s](const std::optional<TriadCalibration>& c, const char* bias_key, const char* scale_key,
                         double to_unit, const char* unit) {
    // A calibration of raw counts holds the ADC's zero offset in its bias: KF-GINS reads SI
    // increments, which only `inswb apply` makes from counts (and then corrects them itself).
    const bool counts = c && c->counts_input;
    const bool mapped = c && !counts;
    const std::string from = counts ? " 0: " + fs::path(c->source).filename().string() +
                                          " is of raw counts; correct the log with inswb apply and keep 0"
                             : c ? std::string(" from ") + fs::path(c->source).filename().string()
                                 : " (no calibration)";
    s += kv("", bias_key, triple(mapped ? Eigen::Vector3d(c->bias_si() * to_unit) : Eigen::Vector3d::Zero()),
            std::string("[") + unit + "]" + from);
    s += kv("", scale_key, triple(mapped ? Eigen::Vector3d(c->model.scale_factor * 1e6) : Eigen::Vector3d::Zero()),
            "[ppm]" + from);
  };
  init(in.cal.gyro, "initgyrbias", "initgyrscale", units::rad_s_to_deg_h(1.0), "deg/h");
  init(in.cal.accel, "initaccbias", "initaccscale", 1e5, "mGal");
  if (in.cal.gyro) {
    s += kv("", "initbgstd", triple(Eigen::Vector3d(in.cal.gyro->bias_sigma_si() * units::rad_s_to_deg_h(1.0))),
            "[deg/h]");
    s += kv("", "initsgstd", triple(Eigen::Vector3d(in.cal.gyro->scale_factor_sigma * 1e6)), "[ppm]");
  }
  if (in.cal.accel) {
    s += kv("", "initbastd", triple(Eigen::Vector3d(in.cal.accel->bias_sigma_si() * 1e5)), "[mGal]");
    s += kv("", "initsastd", triple(Eigen::Vector3d(in.cal.accel->scale_factor_sigma * 1e6)), "[ppm]");
  }
  double misalignment = 0.0;
  for (const auto& c : {in.cal.gyro, in.cal.accel})
    if (c) misalignment = std::max(misalignment, c->model.misalignment.cwiseAbs().maxCoeff());
  if (misalignment > 0.0)
    s += "# KF-GINS has no misalignment state: the calibration's (up to " + real(units::rad_to_arcsec(misalignment)) +
         " arcsec) is not exported;\n# to use it, correct the log with `inswb apply` and zero the init values.\n";
  return s;
}

}  // namespace

ExportFormat parse_export_format(const std::string& name) {
  for (const auto& [word, f] : kFormats)
    if (name == word) return f;
  throw InputError("unknown export format '" + name + "': one of openvins, vins, orbslam3, kfgins, kalibr");
}

const char* export_format_name(ExportFormat format) {
  for (const auto& [word, f] : kFormats)
    if (f == format) return word;
  return "?";
}

fs::path export_results(const fs::path& dir, const ExportOptions& o, const fs::path& out) {
  if (!std::isfinite(o.inflate) || o.inflate < 1.0)
    throw InputError("inflate must be a finite number >= 1, not " + std::to_string(o.inflate));
  const fs::path noise_file = dir / files::kNoise;
  std::error_code ec;
  if (!fs::is_regular_file(noise_file, ec))
    throw InputError(noise_file.string(), 0, 0, "not found: export reads the noise.json of `inswb allan`");
  if (fs::is_directory(out, ec)) throw InputError(out.string(), 0, 0, "is a folder: give -o the file to write");
  Inputs in;
  in.inflate = o.inflate;
  in.noise_file = noise_file;
  const calib::AllanResult terms = read_noise_terms(noise_file);
  in.measured = export_noise(terms);
  in.terms = scaled_noise_terms(terms, o.inflate);
  in.noise = export_noise(in.terms);
  in.cal = read_export_calibrations(dir);
  if (o.format != ExportFormat::kKalibr)
    for (const auto& [t, name] : {std::pair{&in.noise.gyro, "gyro"}, std::pair{&in.noise.accel, "accel"}})
      if (!t->present)
        throw InputError(noise_file.string(), 0, 0,
                         std::string("has no ") + name + " axes: " + export_format_name(o.format) +
                             " needs the noise of both triads");
  std::vector<fs::path> inputs = {noise_file};
  for (const auto& c : {in.cal.accel, in.cal.gyro})
    if (c) inputs.emplace_back(c->source);
  for (const fs::path& p : inputs)
    if (fs::equivalent(p, out, ec))
      throw InputError(out.string(), 0, 0, "is an input of the export: choose another -o");
  const nlohmann::json prov =
      provenance("export", inputs, {{"to", export_format_name(o.format)}, {"inflate", o.inflate}});
  std::string text;
  switch (o.format) {
    case ExportFormat::kOpenVins:
      text = "%YAML:1.0\n" +
             header(in, prov, o.format, "OpenVINS kalibr_imu_chain.yaml (imu0), keys of rpng/open_vins config/") +
             openvins(in);
      break;
    case ExportFormat::kVins:
      text = "%YAML:1.0\n" + header(in, prov, o.format, "VINS-Mono/Fusion IMU keys: merge them into your VINS config") +
             vins(in);
      break;
    case ExportFormat::kOrbSlam3:
      text = "%YAML:1.0\n" + header(in, prov, o.format, "ORB-SLAM3 IMU keys: merge them into your settings file") +
             orbslam3(in);
      break;
    case ExportFormat::kKfGins:
      text = header(in, prov, o.format, "KF-GINS imunoise and initial IMU errors: merge them into kf-gins.yaml") +
             kfgins(in);
      break;
    case ExportFormat::kKalibr:
      text = header(in, prov, o.format, "Kalibr imu.yaml") + kalibr(in);
      break;
  }
  AtomicFile file(out);
  file.stream() << text;
  file.commit();
  return out;
}

}  // namespace inswb::app
