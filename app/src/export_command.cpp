// `inswb export DIR --to openvins|vins|orbslam3|kfgins|kalibr [--inflate K] -o OUT`: noise.json
// and the calibration files of DIR in another tool's file (docs/exports.md).
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <inswb/app/exit_codes.hpp>
#include <inswb/app/export_formats.hpp>
#include <inswb/devices/error.hpp>
#include <memory>
#include <ostream>

#include "commands.hpp"

namespace inswb::app::detail {
namespace {

struct ExportArgs {
  std::string dir, to, inflate = "1", out;
};

// Parsed here rather than by CLI11 so that a bad number is bad input (exit 2), as a bad format is.
double parse_inflate(const std::string& text) {
  // Decimal only (std::from_chars, general format): strtod also took " 2" and 0x10.
  double v = 0.0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size())
    throw InputError("--inflate: '" + text + "' is not a decimal number");
  return v;
}

int run(const ExportArgs& a, std::ostream& out) {
  ExportOptions o;
  o.format = parse_export_format(a.to);
  o.inflate = parse_inflate(a.inflate);
  const std::filesystem::path written = export_results(a.dir, o, a.out);
  out << "export: wrote " << written.string() << " (" << export_format_name(o.format) << ", inflate " << a.inflate
      << ")\n";
  return kExitOk;
}

}  // namespace

Runner add_export_command(CLI::App& app) {
  auto a = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export", "noise figures and calibration of a results folder in the file another tool reads (docs/exports.md)");
  cmd->add_option("DIR", a->dir, "folder with noise.json (and accel/gyro_calibration.json when present)")->required();
  cmd->add_option("--to", a->to, "openvins, vins, orbslam3, kfgins or kalibr")->required();
  cmd->add_option("--inflate", a->inflate, "multiply the noise figures by K >= 1 (recorded in the file; default 1)");
  cmd->add_option("-o,--output", a->out, "the file to write")->required();
  return [a](std::ostream& out, std::ostream&) { return run(*a, out); };
}

}  // namespace inswb::app::detail
