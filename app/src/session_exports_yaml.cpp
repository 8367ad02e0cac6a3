// `stages.export`: the noise model (and the calibrations) in the files other tools read, a stage
// after allan (docs/sessions.md, docs/exports.md).
#include <algorithm>
#include <cmath>
#include <inswb/app/export_formats.hpp>
#include <inswb/app/result_files.hpp>
#include <inswb/devices/error.hpp>
#include <set>

#include "session_parts.hpp"

namespace inswb::app::detail {
namespace {

using session::Stage;

// Each tool's own name for its file, so that a folder holds one of each without a `file:`.
const char* default_file(ExportFormat f) {
  switch (f) {
    case ExportFormat::kOpenVins:
      return "kalibr_imu_chain.yaml";  // the name OpenVINS's launch files read
    case ExportFormat::kVins:
      return "vins_imu.yaml";
    case ExportFormat::kOrbSlam3:
      return "orbslam3_imu.yaml";
    case ExportFormat::kKfGins:
      return "kfgins_imu.yaml";
    case ExportFormat::kKalibr:
      break;
  }
  return "kalibr_imu.yaml";  // imu.yaml is the allan stage's own
}

// A file name inside DIR that is none of the results.
std::string export_file(const StrictMap& e, ExportFormat format) {
  if (!e.has("file")) return default_file(format);
  const std::string f = e.text("file");
  const std::filesystem::path p(f);
  if (f.empty() || p.has_parent_path() || f == "." || f == "..")
    e.fail(e.node("file"), "'" + e.where("file") + "' must be a file name inside the results folder, not '" + f + "'");
  for (const char* taken : {files::kNoise, files::kAllanCurves, files::kKalibrImu, files::kAccelCalibration,
                            files::kGyroCalibration, files::kManifest, files::kReport, files::kReportHtml})
    if (f == taken) e.fail(e.node("file"), "'" + e.where("file") + "' is " + f + ", a result of the session");
  return f;
}

}  // namespace

session::SessionStage export_stage(const StrictMap& stages, const Context& c, const std::vector<Stage>& upstream) {
  const YAML::Node list = stages.node("export");
  if (!list.IsSequence() || list.size() == 0)
    stages.fail(list, "'" + stages.where("export") + "' must be a list of {to, inflate, file}");
  session::SessionStage st{Stage::kExport, {}, {}, {}, {}, upstream};
  std::set<std::string> seen;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const StrictMap e(list[i], stages.file(), stages.where("export") + "[" + std::to_string(i) + "]",
                      {"to", "inflate", "file"});
    ExportFormat format{};
    try {
      format = parse_export_format(e.text("to"));
    } catch (const InputError& err) {
      e.fail(e.node("to"), err.what());
    }
    const std::optional<double> inflate = number_in(e, "inflate", 1.0, 1e6, true, "");
    const std::string file = export_file(e, format);
    if (!seen.insert(file).second) e.fail(list[i], "two exports write " + file + ": give one a 'file'");
    session::CommandLine& cmd =
        st.commands.emplace_back(std::vector<std::string>{"export"}, std::vector<std::string>{c.out_dir.string()});
    cmd.option("--to", e.text("to"));
    if (inflate) cmd.option("--inflate", short_number(*inflate));
    cmd.output((c.out_dir / file).string());
    st.outputs.push_back(file);
  }
  return st;
}

}  // namespace inswb::app::detail
