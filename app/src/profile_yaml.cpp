// Device profile YAML (docs/profiles.md).
#include <inswb/app/config_yaml.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/frames.hpp>
#include <inswb/devices/grade.hpp>
#include <inswb/devices/units.hpp>
#include <inswb/rotation_table/table.hpp>

#include "config_parts.hpp"
#include "strict_yaml.hpp"

namespace inswb::app {
namespace detail {

Signal parse_signal(const StrictMap& m, const char* key, Signal fallback) {
  const auto w = m.text_opt(key);
  if (!w) return fallback;
  if (*w == "rate") return Signal::kRate;
  if (*w == "increment") return Signal::kIncrement;
  if (*w == "counts") return Signal::kCounts;
  m.fail(m.node(key), "'" + m.where(key) + "' must be one of: rate, increment, counts");
}

double one_of(const StrictMap& m, std::initializer_list<std::pair<const char*, double>> keys_and_factors,
              double fallback) {
  const char* found = nullptr;
  double value = fallback;
  for (const auto& [k, f] : keys_and_factors) {
    if (!m.has(k)) continue;
    if (found) m.fail(m.node(k), "give only one of '" + m.where(found) + "' and '" + m.where(k) + "'");
    found = k;
    value = m.number(k) * f;
    if (value < 0.0) m.fail(m.node(k), "'" + m.where(k) + "' must not be negative");
  }
  return value;
}

}  // namespace detail

namespace {
using detail::one_of;
using detail::StrictMap;

Eigen::Matrix3d parse_axes(const StrictMap& root) {
  if (root.has("axes") && root.has("C_s_b")) root.fail(root.node("C_s_b"), "give either 'axes' or 'C_s_b', not both");
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  if (root.has("axes")) {
    const YAML::Node n = root.node("axes");
    if (!n.IsSequence() || n.size() != 3)
      root.fail(n, "'axes' lists the sensor axis along body x, y, z, e.g. [y, x, -z]");
    for (std::size_t i = 0; i < 3; ++i) {
      try {
        const auto a = rotation_table::parse_signed_axis(n[i].as<std::string>());
        C(static_cast<int>(i), a.axis) = a.sign;
      } catch (const InputError& e) {
        root.fail(n[i], std::string("'axes': ") + e.what());
      }
    }
  } else {
    C = root.mat3_opt("C_s_b").value_or(Eigen::Matrix3d::Identity());
  }
  if (!is_signed_permutation(C))
    root.fail(root.has("axes") ? root.node("axes") : root.node("C_s_b"),
              "the axis map must be a proper signed permutation (a rotation)");
  return C;
}

void parse_gyro(const StrictMap& g, DeviceProfile& p) {
  p.gyro.output = detail::parse_signal(g, "output", Signal::kRate);
  p.gyro.range = one_of(g, {{"range_deg_s", units::kDegToRad}}, 0.0);
  p.gyro.sensitivity =
      one_of(g, {{"sensitivity_counts_per_deg_s", units::kRadToDeg}, {"sensitivity_counts_per_rad_s", 1.0}}, 1.0);
  p.gyro.offset_counts = g.vec3_opt("offset_counts").value_or(Eigen::Vector3d::Zero());
  p.spec.gyro_arw = one_of(g, {{"arw_deg_rth", units::deg_rth_to_rad_s_rthz(1.0)}}, 0.0);
  p.spec.gyro_bias_instability = one_of(g, {{"bias_instability_deg_h", units::deg_h_to_rad_s(1.0)}}, 0.0);
  p.spec.gyro_bias_repeatability = one_of(
      g, {{"bias_repeatability_deg_h", units::deg_h_to_rad_s(1.0)}, {"bias_repeatability_deg_s", units::kDegToRad}},
      0.0);
  p.spec.gyro_rate_random_walk = one_of(g, {{"rrw_deg_h_rth", units::deg_h_rth_to_rad_s2_rthz(1.0)}}, 0.0);
  if (p.gyro.output == Signal::kCounts &&
      !(g.has("sensitivity_counts_per_deg_s") || g.has("sensitivity_counts_per_rad_s")))
    g.fail(g.node("output"),
           "a gyro with counts output needs sensitivity_counts_per_deg_s or sensitivity_counts_per_rad_s");
}

void parse_accel(const StrictMap& a, DeviceProfile& p) {
  const double g0 = units::kStandardGravity;
  p.accel.output = detail::parse_signal(a, "output", Signal::kRate);
  p.accel.range = one_of(a, {{"range_g", g0}}, 0.0);
  p.accel.sensitivity = one_of(a, {{"sensitivity_counts_per_g", 1.0 / g0}, {"sensitivity_counts_per_mps2", 1.0}}, 1.0);
  p.accel.offset_counts = a.vec3_opt("offset_counts").value_or(Eigen::Vector3d::Zero());
  p.spec.accel_vrw = one_of(
      a, {{"vrw_mps_rth", units::mps_rth_to_mps2_rthz(1.0)}, {"vrw_ug_rthz", units::ug_rthz_to_mps2_rthz(1.0)}}, 0.0);
  p.spec.accel_bias_instability = one_of(
      a, {{"bias_instability_ug", units::ug_to_mps2(1.0)}, {"bias_instability_mg", units::mg_to_mps2(1.0)}}, 0.0);
  p.spec.accel_bias_repeatability = one_of(
      a, {{"bias_repeatability_ug", units::ug_to_mps2(1.0)}, {"bias_repeatability_mg", units::mg_to_mps2(1.0)}}, 0.0);
  p.spec.accel_rate_random_walk = one_of(a, {{"rrw_ug_rth", units::ug_to_mps2(1.0) / 60.0}}, 0.0);
  if (p.accel.output == Signal::kCounts && !(a.has("sensitivity_counts_per_g") || a.has("sensitivity_counts_per_mps2")))
    a.fail(a.node("output"),
           "an accelerometer with counts output needs sensitivity_counts_per_g or sensitivity_counts_per_mps2");
}

}  // namespace

DeviceProfile load_profile_unguarded(const std::filesystem::path& path) {
  const YAML::Node doc = detail::load_yaml(path);
  const StrictMap root(
      doc, path.string(), "",
      {"schema_version", "name", "grade", "rate_hz", "axes", "C_s_b", "gyro", "accel", "source", "notes"});
  if (root.number_opt("schema_version").value_or(1.0) != 1.0)
    root.fail(root.node("schema_version"), "schema_version must be 1");
  DeviceProfile p;
  p.id = path.stem().string();
  p.name = root.text_opt("name").value_or(p.id);
  const std::string grade = root.text_opt("grade").value_or("");  // empty: none, as when absent
  p.grade = grade_from_name(grade);
  if (!grade.empty() && !p.grade) root.fail(root.node("grade"), "'grade' must be one of: " + grade_names());
  p.rate_hz = root.number_opt("rate_hz").value_or(0.0);
  if (p.rate_hz < 0.0) root.fail(root.node("rate_hz"), "'rate_hz' must be positive");
  p.C_s_b = parse_axes(root);
  p.axes_declared = root.has("axes") || root.has("C_s_b");
  static const std::initializer_list<const char*> kGyroKeys = {"output",
                                                               "range_deg_s",
                                                               "sensitivity_counts_per_deg_s",
                                                               "sensitivity_counts_per_rad_s",
                                                               "offset_counts",
                                                               "arw_deg_rth",
                                                               "bias_instability_deg_h",
                                                               "bias_repeatability_deg_h",
                                                               "bias_repeatability_deg_s",
                                                               "rrw_deg_h_rth"};
  static const std::initializer_list<const char*> kAccelKeys = {"output",
                                                                "range_g",
                                                                "sensitivity_counts_per_g",
                                                                "sensitivity_counts_per_mps2",
                                                                "offset_counts",
                                                                "vrw_mps_rth",
                                                                "vrw_ug_rthz",
                                                                "bias_instability_ug",
                                                                "bias_instability_mg",
                                                                "bias_repeatability_ug",
                                                                "bias_repeatability_mg",
                                                                "rrw_ug_rth"};
  if (const auto g = root.map_opt("gyro", kGyroKeys)) parse_gyro(*g, p);
  if (const auto a = root.map_opt("accel", kAccelKeys)) parse_accel(*a, p);
  return p;
}

std::vector<calib::PlannedPose> load_pose_plan_unguarded(const std::filesystem::path& path) {
  const YAML::Node doc = detail::load_yaml(path);
  const StrictMap root(doc, path.string(), "", {"schema_version", "description", "poses"});
  if (root.number_opt("schema_version").value_or(1.0) != 1.0)
    root.fail(root.node("schema_version"), "schema_version must be 1");
  const YAML::Node poses = root.node("poses");
  if (!poses || !poses.IsSequence() || poses.size() < 6)
    root.fail(doc, "'poses' must list at least six poses (name, up)");
  std::vector<calib::PlannedPose> plan;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const StrictMap p(poses[i], path.string(), "poses[" + std::to_string(i) + "]", {"name", "up"});
    calib::PlannedPose pose;
    pose.name = p.text("name");
    try {
      const auto a = rotation_table::parse_signed_axis(p.text("up"));
      pose.up_b = Eigen::Vector3d::Zero();
      pose.up_b[a.axis] = a.sign;
    } catch (const InputError& e) {
      p.fail(p.node("up"), e.what());
    }
    plan.push_back(pose);
  }
  return plan;
}

DeviceProfile load_profile(const std::filesystem::path& path) {
  return detail::yaml_guard(path, [&] { return load_profile_unguarded(path); });
}

std::vector<calib::PlannedPose> load_pose_plan(const std::filesystem::path& path) {
  return detail::yaml_guard(path, [&] { return load_pose_plan_unguarded(path); });
}

}  // namespace inswb::app
