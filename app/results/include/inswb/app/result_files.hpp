#pragma once
// The names of the files the commands write into their output folder (DESIGN "Command line and
// files", docs/sessions.md), spelled once: for the commands that write them and for the session
// runner and the history that find them.
namespace inswb::app::files {

inline constexpr char kAccelCalibration[] = "accel_calibration.json";
inline constexpr char kGyroCalibration[] = "gyro_calibration.json";
inline constexpr char kThermalCalibration[] = "thermal_calibration.json";
inline constexpr char kNoise[] = "noise.json";
inline constexpr char kAllanCurves[] = "allan.csv";
inline constexpr char kKalibrImu[] = "imu.yaml";
inline constexpr char kInspect[] = "inspect.json";
inline constexpr char kAlignment[] = "alignment.json";
inline constexpr char kAlignmentSeries[] = "alignment.csv";
inline constexpr char kPreprocessing[] = "preprocessing.csv";
inline constexpr char kTruth[] = "truth.json";
inline constexpr char kReport[] = "report.pdf";
inline constexpr char kReportHtml[] = "report.html";  // beside the PDF, self-contained
/// `inswb run`: the Allan log corrected by the session's calibrations.
inline constexpr char kCorrectedLog[] = "allan_corrected.csv";
inline constexpr char kManifest[] = "manifest.json";
/// `inswb run`: every session of the unit, for the report's history page.
inline constexpr char kHistory[] = "history.json";
/// `inswb run`: the unit's other sessions, for the alignment's bias prior.
inline constexpr char kUnitHistory[] = "unit_history.json";

}  // namespace inswb::app::files
