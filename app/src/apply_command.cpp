// `inswb apply LOG --calibration F... -o OUT.csv`: x = K (u − b) for each calibrated triad, the
// corrected log written as generic CSV in SI.
#include <inswb/app/calibration_io.hpp>
#include <inswb/app/exit_codes.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/devices/log_io.hpp>

#include <memory>
#include <ostream>

#include "commands.hpp"
#include "input_options.hpp"

namespace inswb::app::detail {
namespace {

struct ApplyArgs {
  InputArgs input;
  std::vector<std::string> calibrations;
  std::string out;
};

int run(const ApplyArgs& a, std::ostream& out) {
  const ResolvedInput in = resolve_input(a.input);
  ImuLog log = read_imu_log(a.input.log, in.read);
  bool done[2] = {false, false};
  for (const auto& file : a.calibrations) {
    const LoadedCalibration c = load_calibration(file);
    const int triad = c.accelerometer ? 1 : 0;
    if (done[triad]) throw InputError(file, 0, 0, std::string("a second ") + (c.accelerometer ? "accelerometer" : "gyro") + " calibration");
    Signal& sig = triad == 0 ? log.gyro_signal : log.accel_signal;
    if (!(triad == 0 ? log.has_gyro() : log.has_accel()))
      throw InputError(a.input.log, 0, 0, std::string("the log has no ") + (c.accelerometer ? "accelerometer" : "gyro") + " triad to correct");
    if (c.counts_input != (sig == Signal::kCounts))
      throw InputError(file, 0, 0, std::string("the calibration maps ") + (c.counts_input ? "raw counts" : "SI rates") +
                                       " but the log holds " + signal_name(sig) + ": read it with the unit the calibration was made from");
    if (sig == Signal::kIncrement) throw InputError(a.input.log, 0, 0, "increments: apply calibrations to rates or counts");
    for (std::size_t k = 0; k < log.size(); ++k) {
      const int o = 3 * triad;
      const Eigen::Vector3d u(log.channel[o][k], log.channel[o + 1][k], log.channel[o + 2][k]);
      const Eigen::Vector3d x = c.correction * (u - c.model.bias);
      for (int i = 0; i < 3; ++i) log.channel[o + i][k] = x[i];
    }
    sig = Signal::kRate;
    done[triad] = true;
  }
  write_imu_log(log, a.out, LogFormat::kCsv);
  out << "applied " << a.calibrations.size() << " calibration(s) to " << log.size() << " samples -> " << a.out << '\n';
  return kExitOk;
}

}  // namespace

Runner add_apply_command(CLI::App& app) {
  auto a = std::make_shared<ApplyArgs>();
  CLI::App* cmd = app.add_subcommand("apply", "corrected log in SI from calibration files");
  add_input_options(*cmd, a->input);
  cmd->add_option("--calibration", a->calibrations, "accel_calibration.json and/or gyro_calibration.json")->required();
  cmd->add_option("-o,--output", a->out, "corrected log, generic CSV")->required();
  return [a](std::ostream& out, std::ostream&) { return run(*a, out); };
}

}  // namespace inswb::app::detail
