// What `inswb export` reads (noise.json, the calibration files) and derives from it for the
// formats: the conservative triad figures, OpenVINS's intrinsics, a Gauss–Markov bias.
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <inswb/app/calibration_io.hpp>
#include <inswb/app/export_formats.hpp>
#include <inswb/app/json_io.hpp>
#include <inswb/app/result_files.hpp>
#include <inswb/devices/error.hpp>

namespace inswb::app {
namespace {
using nlohmann::json;
namespace fs = std::filesystem;

[[noreturn]] void bad_key(const fs::path& file, const std::string& key, const std::string& why) {
  throw InputError(file.string(), 0, 0, "key '" + key + "' " + why + " (not a noise.json of inswb allan, schema 1)");
}

const json& member(const json& j, const std::string& name, const fs::path& file, const std::string& key) {
  if (!j.is_object()) bad_key(file, key.substr(0, key.rfind('.')), "must be an object");
  const auto it = j.find(name);
  if (it == j.end()) bad_key(file, key, "is missing");
  return *it;
}

double finite_number(const json& j, const fs::path& file, const std::string& key) {
  if (!j.is_number()) bad_key(file, key, "must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v) || v < 0.0) bad_key(file, key, "must be a finite number >= 0");
  return v;
}

// The SI unit noise.json writes beside each term (allan_output.cpp): a file in other units is refused.
const char* expected_unit(calib::Term t, bool gyro) {
  switch (t) {
    case calib::kWhite:
      return gyro ? "rad/s/sqrt(Hz)" : "m/s^2/sqrt(Hz)";
    case calib::kRandomWalk:
      return gyro ? "rad/s^2/sqrt(Hz)" : "m/s^3/sqrt(Hz)";
    default:
      return gyro ? "rad/s" : "m/s^2";
  }
}

calib::TermEstimate read_term(const json& terms, calib::Term t, bool gyro, const fs::path& file,
                              const std::string& prefix) {
  const std::string key = prefix + "." + calib::term_name(t);
  const json& j = member(terms, calib::term_name(t), file, key);
  calib::TermEstimate e;
  const json& id = member(j, "identifiable", file, key + ".identifiable");
  if (!id.is_boolean()) bad_key(file, key + ".identifiable", "must be true or false");
  e.identifiable = id.get<bool>();
  e.value = finite_number(member(j, "value", file, key + ".value"), file, key + ".value");
  e.hi = finite_number(member(j, "hi", file, key + ".hi"), file, key + ".hi");
  e.lo = finite_number(member(j, "lo", file, key + ".lo"), file, key + ".lo");
  const json& unit = member(j, "unit", file, key + ".unit");
  if (!unit.is_string() || unit.get<std::string>() != expected_unit(t, gyro))
    bad_key(file, key + ".unit", std::string("must be \"") + expected_unit(t, gyro) + "\"");
  return e;
}

std::optional<Channel> channel_named(const std::string& name) {
  for (int c = 0; c < kChannelCount; ++c)
    if (calib::axis_name(static_cast<Channel>(c)) == name) return static_cast<Channel>(c);
  return std::nullopt;
}

// The conservative figure of one term over a triad's axes, as calib::filter_noise takes it.
void widen(double& figure, bool& bounded, const calib::TermEstimate& e) {
  figure = std::max(figure, e.identifiable ? e.value : e.hi);
  bounded = bounded || !e.identifiable;
}

}  // namespace

calib::AllanResult read_noise_terms(const fs::path& file) {
  const json j = read_json_file(file);
  if (!j.is_object()) bad_key(file, "(top level)", "must be an object");
  const json& schema = member(j, "schema_version", file, "schema_version");
  if (!schema.is_number_integer() || schema.get<int>() != 1) bad_key(file, "schema_version", "must be 1");
  calib::AllanResult r;
  r.sample_rate_hz = finite_number(member(j, "sample_rate_hz", file, "sample_rate_hz"), file, "sample_rate_hz");
  if (!(r.sample_rate_hz > 0.0)) bad_key(file, "sample_rate_hz", "must be > 0");
  const json& axes = member(j, "axes", file, "axes");
  if (!axes.is_object() || axes.empty()) bad_key(file, "axes", "must be an object with at least one axis");
  for (const auto& [name, a] : axes.items()) {
    const std::optional<Channel> c = channel_named(name);
    if (!c) bad_key(file, "axes." + name, "is not an axis (gyro_x ... accel_z)");
    const bool gyro = static_cast<int>(*c) < 3;
    const std::string prefix = "axes." + name + ".terms";
    const json& terms = member(a, "terms", file, prefix);
    calib::AxisResult axis;
    axis.channel = *c;
    for (calib::Term t : {calib::kWhite, calib::kBiasInstability, calib::kRandomWalk})
      axis.fit.terms[t] = read_term(terms, t, gyro, file, prefix);
    // A rejected model's read-offs, which filter_noise takes where they lead (as imu.yaml does).
    const auto rejected = a.find("model_rejected");
    axis.model_rejected = rejected != a.end() && rejected->is_boolean() && rejected->get<bool>();
    if (const auto ro = a.find("ieee_read_offs"); ro != a.end() && ro->is_object())
      for (auto [key, slot] : {std::pair{"white", &axis.read_offs.white}, {"random_walk", &axis.read_offs.random_walk}})
        if (ro->contains(key) && (*ro)[key].is_number() && std::isfinite((*ro)[key].get<double>()))
          *slot = (*ro)[key].get<double>();
    r.axes.push_back(axis);
  }
  return r;
}

calib::AllanResult scaled_noise_terms(calib::AllanResult r, double factor) {
  for (calib::AxisResult& a : r.axes)
    for (calib::TermEstimate& e : a.fit.terms) {
      e.value *= factor;
      e.lo *= factor;
      e.hi *= factor;
    }
  return r;
}

ExportNoise export_noise(const calib::AllanResult& r) {
  // White and random walk from the function imu.yaml is written from, so that they cannot differ.
  const calib::FilterNoise f = calib::filter_noise(r);
  ExportNoise n;
  n.sample_rate_hz = r.sample_rate_hz;
  for (auto [out, in] : {std::pair{&n.gyro, &f.gyro}, std::pair{&n.accel, &f.accel}}) {
    out->present = in->present;
    out->white = in->white;
    out->white_bounded = in->white_bounded;
    out->random_walk = in->random_walk;
    out->random_walk_bounded = in->random_walk_bounded;
  }
  for (const calib::AxisResult& a : r.axes) {
    TriadExportNoise& t = static_cast<int>(a.channel) < 3 ? n.gyro : n.accel;
    widen(t.bias_instability, t.bias_instability_bounded, a.fit.terms[calib::kBiasInstability]);
  }
  return n;
}

OpenVinsTriad openvins_triad(const Eigen::Matrix3d& K, const std::string& source) {
  if (!(K.determinant() > 0.0) || !K.allFinite())
    throw InputError(source, 0, 0, "correction_matrix is singular or turns the axes inside out: no intrinsics");
  // QL through QR of the reversed matrix: J K J = Q R gives K = (J Q J)(J R J), J the exchange
  // matrix; J R J is lower triangular. Signs make the diagonal positive (unique, det R_s_i = +1).
  const Eigen::Matrix3d J = Eigen::Matrix3d::Identity().rowwise().reverse();
  const Eigen::HouseholderQR<Eigen::Matrix3d> qr(J * K * J);
  Eigen::Matrix3d Q = qr.householderQ();
  Eigen::Matrix3d R = qr.matrixQR().triangularView<Eigen::Upper>();
  const Eigen::Vector3d s = R.diagonal().unaryExpr([](double d) { return d < 0.0 ? -1.0 : 1.0; });
  Q = Q * s.asDiagonal();
  R = s.asDiagonal() * R;
  const Eigen::Matrix3d R_sensor_to_imu = J * Q * J, D = J * R * J;
  OpenVinsTriad t;
  t.T = D.inverse();
  t.T.triangularView<Eigen::StrictlyUpper>().setZero();  // zero already, up to rounding
  t.R_imu_to_sensor = R_sensor_to_imu.transpose();
  return t;
}

GaussMarkov gauss_markov(double B, double K) {
  GaussMarkov g;
  g.sigma = kFlickerFloorPerB / kGaussMarkovPeakPerSigma * B;
  // 2σ²/T = K²: a random walk below resolution (K an upper bound) gives a lower bound on T.
  g.corr_time_s = K > 0.0 ? 2.0 * g.sigma * g.sigma / (K * K) : 0.0;
  return g;
}

ExportCalibrations read_export_calibrations(const fs::path& dir) {
  ExportCalibrations c;
  const fs::path accel = dir / files::kAccelCalibration, gyro = dir / files::kGyroCalibration;
  std::error_code ec;
  if (fs::exists(accel, ec)) {
    c.accel = load_calibration(accel);
    if (c.accel->triad != Triad::kAccel)
      throw InputError(accel.string(), 0, 0, "is not an accelerometer calibration ('sensor')");
    const json j = read_json_file(accel);
    if (const auto g = j.find("g_mps2"); g != j.end() && g->is_number() && g->get<double>() > 0.0)
      c.accel_g_mps2 = g->get<double>();
  }
  if (fs::exists(gyro, ec)) {
    c.gyro = load_calibration(gyro);
    if (c.gyro->triad != Triad::kGyro) throw InputError(gyro.string(), 0, 0, "is not a gyro calibration ('sensor')");
  }
  return c;
}

}  // namespace inswb::app
