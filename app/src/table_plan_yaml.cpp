// The EVO-20M session plan YAML (docs/table.md "Plan").
#include <inswb/app/config_yaml.hpp>
#include <inswb/devices/units.hpp>

#include "config_parts.hpp"
#include "strict_yaml.hpp"

namespace inswb::app {

rotation_table::TablePlan load_table_plan_unguarded(const std::filesystem::path& path) {
  const YAML::Node doc = detail::load_yaml(path);
  const detail::StrictMap root(doc, path.string(), "",
                               {"schema_version", "description", "zero_azimuth_deg", "accel_deg_s2", "runs"});
  if (root.number_opt("schema_version").value_or(1.0) != 1.0)
    root.fail(root.node("schema_version"), "schema_version must be 1");
  const YAML::Node runs = root.node("runs");
  if (!runs || !runs.IsSequence() || runs.size() == 0)
    root.fail(doc, "'runs' must list the table runs (mounting, segments)");
  // The table's angular acceleration between segments: a ramp of zero (or negative) length-per-rate
  // has no meaning, refused here at its line rather than deep in the segmentation.
  const auto check_accel = [&](const detail::StrictMap& m) {
    if (const auto a = m.number_opt("accel_deg_s2"); a && !(*a > 0.0))
      m.fail(m.node("accel_deg_s2"), "'" + m.where("accel_deg_s2") +
                                         "' must be a positive angular acceleration in deg/s^2 (got " +
                                         std::to_string(*a) + ")");
  };
  check_accel(root);
  rotation_table::TablePlan plan;
  const std::optional<double> azimuth = root.number_opt("zero_azimuth_deg");
  plan.azimuth_known = azimuth.has_value();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const detail::StrictMap r(runs[i], path.string(), "runs[" + std::to_string(i) + "]",
                              {"name", "log", "mounting", "start_angle_deg", "accel_deg_s2", "segments"});
    check_accel(r);
    rotation_table::TablePlanRun run;
    run.name = r.text_opt("name").value_or("run " + std::to_string(i + 1));
    run.log = r.text_opt("log").value_or("");
    run.run = detail::parse_table_run(r);
    if (!r.has("accel_deg_s2") && root.has("accel_deg_s2"))
      run.run.accel_rad_s2 = units::deg_to_rad(root.number("accel_deg_s2"));
    run.run.zero_azimuth_rad = units::deg_to_rad(azimuth.value_or(0.0));
    if (run.run.segments.front().kind != rotation_table::TableSegment::Kind::kStatic)
      r.fail(r.node("segments"),
             "a run must start at rest (a static segment first): the output at rest anchors the segmentation");
    plan.runs.push_back(run);
  }
  return plan;
}

rotation_table::TablePlan load_table_plan(const std::filesystem::path& path) {
  return detail::yaml_guard(path, [&] { return load_table_plan_unguarded(path); });
}

}  // namespace inswb::app
