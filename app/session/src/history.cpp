// The key figures of a session's result files, and where the history lives by default.
#include <cstdlib>
#include <inswb/app/align_output.hpp>
#include <inswb/app/allan_output.hpp>
#include <inswb/app/calibration_io.hpp>
#include <inswb/app/result_files.hpp>
#include <inswb/session/history_store.hpp>

namespace inswb::session {
namespace {

namespace fs = std::filesystem;
using app::AlignmentRecord;
using app::NoiseAxisRecord;
using app::NoiseRecord;
using app::NoiseTermRecord;
const char* kAxes[] = {"x", "y", "z"};

bool present(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

// bias, scale factor (and the accelerometer's three, the gyro's six angles) with their σ, in SI.
void calibration_figures(const TriadCalibration& c, const std::string& stage, const char* unit,
                         std::vector<HistoryFigure>& out) {
  const Eigen::Vector3d bias = c.bias_si(), bias_sigma = c.bias_sigma_si();
  for (int a = 0; a < 3; ++a) {
    out.push_back({stage, std::string("bias_") + kAxes[a], unit, bias[a], bias_sigma[a]});
    out.push_back(
        {stage, std::string("scale_factor_") + kAxes[a], "1", c.model.scale_factor[a], c.scale_factor_sigma[a]});
  }
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) {
      if (r == k || (c.triad == Triad::kAccel && k > r)) continue;  // the accelerometer defines the body frame
      out.push_back({stage, std::string("misalignment_") + kAxes[r] + kAxes[k], "rad", c.model.misalignment(r, k),
                     c.misalignment_sigma(r, k)});
    }
}

void noise_figures(const NoiseRecord& n, std::vector<HistoryFigure>& out) {
  for (const NoiseAxisRecord& a : n.axes)
    for (const auto& [term, t] :
         {std::pair<const char*, const NoiseTermRecord&>{"white", a.white}, {"bias_instability", a.bias_instability}}) {
      // An unresolved term enters through its upper bound, flagged as such.
      const bool resolved = t.identifiable;
      out.push_back({"allan", a.axis + "." + term, t.unit, resolved ? t.value : t.hi,
                     resolved ? 0.5 * (t.hi - t.lo) : 0.0, !resolved});
    }
}

void alignment_figures(const AlignmentRecord& al, std::vector<HistoryFigure>& out) {
  out.push_back({"align", "roll", "rad", al.roll_rad, al.roll_sigma_rad});
  out.push_back({"align", "pitch", "rad", al.pitch_rad, al.pitch_sigma_rad});
  if (al.yaw_rad)
    out.push_back({"align", "yaw", "rad", *al.yaw_rad, al.yaw_sigma_rad.value_or(0.0)});  // levelled: none
  for (int a = 0; a < 3; ++a)
    out.push_back(
        {"align", std::string("gyro_bias_") + kAxes[a], "rad/s", al.gyro_bias_rad_s[a], al.gyro_bias_sigma_rad_s[a]});
}

}  // namespace

fs::path default_history_path() {
  if (const char* p = std::getenv("INSWB_HISTORY_DB"); p && *p) return p;
  if (const char* x = std::getenv("XDG_DATA_HOME"); x && *x) return fs::path(x) / "inswb/history.sqlite";
  if (const char* h = std::getenv("HOME"); h && *h) return fs::path(h) / ".local/share/inswb/history.sqlite";
  return "inswb-history.sqlite";
}

std::vector<HistoryFigure> figures_of(const fs::path& dir) {
  std::vector<HistoryFigure> out;
  if (const fs::path a = dir / app::files::kAccelCalibration; present(a))
    calibration_figures(app::load_calibration(a), "accel", "m/s^2", out);
  if (const fs::path g = dir / app::files::kGyroCalibration; present(g))
    calibration_figures(app::load_calibration(g), "gyro", "rad/s", out);
  if (const fs::path n = dir / app::files::kNoise; present(n)) noise_figures(app::load_noise(n), out);
  if (const fs::path al = dir / app::files::kAlignment; present(al)) alignment_figures(app::load_alignment(al), out);
  return out;
}

}  // namespace inswb::session
