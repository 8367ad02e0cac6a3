#include <cmath>
#include <cstdio>
#include <inswb/app/calibration_io.hpp>
#include <inswb/app/gyro_output.hpp>
#include <inswb/app/json_io.hpp>
#include <inswb/devices/units.hpp>
#include <ostream>

namespace inswb::app {
namespace {

using nlohmann::json;
using rotation_table::TableSegment;

const char* kind_name(TableSegment::Kind k) {
  return k == TableSegment::Kind::kStatic ? "static" : k == TableSegment::Kind::kRate ? "rate" : "turn";
}

json ppm_or_null(const Eigen::Vector3d& v) {
  json a = json::array();
  for (int i = 0; i < 3; ++i) a.push_back(std::isfinite(v[i]) ? json(v[i]) : json(nullptr));
  return a;
}

}  // namespace

json gyro_table_json(const calib::GyroCalibration& g, const std::vector<calib::GyroRun>& runs,
                     const std::vector<std::string>& logs, const calib::GyroTableOptions& o, bool counts) {
  json j = gyro_model_json(g.model, g.covariance, counts);
  json segments = json::array();
  for (const auto& w : g.windows) {
    segments.push_back({{"run", runs[static_cast<std::size_t>(w.run)].name},
                        {"segment", w.segment},
                        {"kind", kind_name(w.kind)},
                        {"rate_deg_s", units::rad_to_deg(w.rate_rad_s)},
                        {"angle_deg", units::rad_to_deg(w.angle_rad)},
                        {"duration_s", w.duration_s},
                        {"residual_rad_s", json_vec(w.residual_rad_s)},
                        {"residual_before_rad_s", json_vec(w.before_rad_s)},
                        {"sigma_rad_s", json_vec(w.sigma_rad_s)}});
  }
  json run_list = json::array();
  for (std::size_t r = 0; r < runs.size(); ++r)
    run_list.push_back({{"name", runs[r].name},
                        {"log", logs[r]},
                        {"offset_s", runs[r].segmentation.offset_s},
                        {"table_axis_b", json_vec(g.table_axis_b[r])},
                        {"windows", runs[r].segmentation.windows.size()}});
  j.update(
      {{"method", "EVO-20M rate table: window means against the plan, Earth rate per mounting, azimuth and latitude"},
       {"residual_rms_rad_s", g.residual_rms_rad_s},
       {"residual_rms_before_rad_s", g.residual_rms_before_rad_s},
       {"reduced_chi2", g.reduced_chi2},
       {"condition_number", g.condition_number},
       {"scale_factor_nonlinearity_ppm", ppm_or_null(g.sf_nonlinearity_ppm)},
       {"scale_factor_asymmetry_ppm", ppm_or_null(g.sf_asymmetry_ppm)},
       {"table",
        {{"zero_azimuth_deg", units::rad_to_deg(g.azimuth_rad)},
         {"zero_azimuth_sigma_deg", std::isfinite(g.azimuth_sigma_rad)
                                        ? nlohmann::json(units::rad_to_deg(g.azimuth_sigma_rad))
                                        : nlohmann::json(nullptr)},
         {"azimuth_observable", g.azimuth_observable},
         {"azimuth_note", g.azimuth_note},
         {"azimuth_estimated", g.azimuth_estimated}}},
       {"site", {{"lat_deg", units::rad_to_deg(o.site.lat_rad)}, {"h_m", o.site.h_m}}},
       {"runs", run_list},
       {"segments_used", segments},
       {"solver", g.solver}});
  return j;
}

void print_gyro_model(std::ostream& out, const TriadModel& m, const Eigen::Matrix<double, calib::kGyroParams, 1>& s,
                      bool counts) {
  char b[256];
  for (int a = 0; a < 3; ++a) {
    if (counts) {
      std::snprintf(b, sizeof b, "  %c: bias %.3f +- %.3f counts, scale factor %.0f +- %.0f ppm\n", "xyz"[a], m.bias[a],
                    s[calib::kGyroBias + a], m.scale_factor[a] * 1e6, s[calib::kGyroScale + a] * 1e6);
    } else {
      std::snprintf(b, sizeof b, "  %c: bias %.3f +- %.3f deg/h, scale factor %.1f +- %.1f ppm\n", "xyz"[a],
                    units::rad_s_to_deg_h(m.bias[a]), units::rad_s_to_deg_h(s[calib::kGyroBias + a]),
                    m.scale_factor[a] * 1e6, s[calib::kGyroScale + a] * 1e6);
    }
    out << b;
  }
  const auto as = [](double r) { return units::rad_to_arcsec(r); };
  const auto pair = [&](int r, int c) {
    std::snprintf(b, sizeof b, "  %c%c %.1f +- %.1f", "xyz"[r], "xyz"[c], as(m.misalignment(r, c)),
                  as(s[calib::gyro_misalignment_index(r, c)]));
    return std::string(b);
  };
  out << "  misalignment [arcsec]:" << pair(0, 1) << pair(0, 2) << pair(1, 0) << '\n';
  out << "                       " << pair(1, 2) << pair(2, 0) << pair(2, 1) << '\n';
}

void print_gyro_summary(std::ostream& out, const calib::GyroCalibration& g, const std::vector<calib::GyroRun>& runs,
                        bool counts) {
  char b[256];
  out << "calibrate gyro: " << runs.size() << " table runs, " << g.windows.size() << " windows\n";
  for (const auto& r : runs) {
    std::snprintf(b, sizeof b, "  run %s: plan found at %.3f s in its log, %zu windows\n", r.name.c_str(),
                  r.segmentation.offset_s, r.segmentation.windows.size());
    out << b;
  }
  print_gyro_model(out, g.model, g.sigma, counts);
  if (g.azimuth_observable) {
    std::snprintf(b, sizeof b, "  table zero azimuth %.4f +- %.4f deg (%s)\n", units::rad_to_deg(g.azimuth_rad),
                  units::rad_to_deg(g.azimuth_sigma_rad), g.azimuth_estimated ? "fitted" : "from the plan");
    out << b;
  } else {
    out << "  table zero azimuth: NOT OBSERVABLE: " << g.azimuth_note << '\n';
  }
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(g.sf_nonlinearity_ppm[a]) && !std::isfinite(g.sf_asymmetry_ppm[a])) continue;
    std::snprintf(b, sizeof b, "  %c: scale-factor nonlinearity %.1f ppm, asymmetry %.1f ppm\n", "xyz"[a],
                  g.sf_nonlinearity_ppm[a], g.sf_asymmetry_ppm[a]);
    out << b;
  }
  std::snprintf(b, sizeof b, "  window residual rms: %.4f deg/h after, %.2f deg/h with the nominal model\n",
                units::rad_s_to_deg_h(g.residual_rms_rad_s), units::rad_s_to_deg_h(g.residual_rms_before_rad_s));
  out << b;
}

}  // namespace inswb::app
