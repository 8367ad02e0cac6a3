#pragma once
// alignment.json, alignment.csv and preprocessing.csv (DESIGN "alignment.json") and the
// console summary of `inswb align`.
#include <filesystem>
#include <inswb/align/static_alignment.hpp>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace inswb::app {

struct AlignmentReportInputs {
  const align::StaticAlignment& run;
  const align::AlignmentOptions& options;
};

nlohmann::json alignment_json(const AlignmentReportInputs& in);

/// What the rest of inswb reads of an alignment.json (SI). A levelled alignment has no heading.
struct AlignmentRecord {
  std::string status;  // ok, levelled
  double roll_rad = 0.0, pitch_rad = 0.0;
  double roll_sigma_rad = 0.0, pitch_sigma_rad = 0.0;
  std::optional<double> yaw_rad, yaw_sigma_rad;  // absent when levelled
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero(), gyro_bias_sigma_rad_s = Eigen::Vector3d::Zero();
};
/// InputError naming the file for anything but an alignment.json of schema 1.
AlignmentRecord load_alignment(const std::filesystem::path& path);
std::string alignment_csv(const AlignmentReportInputs& in);
std::string preprocessing_csv(const align::AlignmentResult& r);
void print_alignment_summary(std::ostream& out, const AlignmentReportInputs& in);

}  // namespace inswb::app
