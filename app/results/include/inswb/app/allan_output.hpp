#pragma once
// The files and the console text of `inswb allan` (DESIGN "noise.json", docs/allan.md), and
// noise.json read back.
#include <filesystem>
#include <inswb/calib/characterize.hpp>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace inswb::app {

nlohmann::json noise_json(const calib::AllanResult& r, const std::vector<calib::SpecLine>& spec);

/// The level a `--confidence` word names: 0.68 (the 1σ level calib::kOneSigma), 0.90, 0.95 or
/// 0.99; InputError naming `option` and the allowed values for any other word.
double confidence_option(const std::string& word, const std::string& option = "--confidence");

/// One fitted term of one axis as noise.json holds it (SI, bounds at the file's "confidence").
struct NoiseTermRecord {
  double value = 0.0, lo = 0.0, hi = 0.0;
  bool identifiable = true;  // false: the log could not resolve it and `hi` bounds it
  std::string unit;
};
struct NoiseAxisRecord {
  std::string axis;  // gyro_x ... accel_z
  NoiseTermRecord white, bias_instability;
};
/// One line of the spec check (SI).
struct SpecRecord {
  std::string axis, term, verdict, source;  // verdict PASS, MARGINAL or FAIL
  double measured = 0.0, lo = 0.0, hi = 0.0, limit = 0.0;
  double confidence = calib::kOneSigma;  // the level of lo/hi and of the verdict
};
/// What the rest of inswb reads of a noise.json: the terms of every axis in the file and the spec
/// lines (none when the Allan run had no spec sheet).
struct NoiseRecord {
  double confidence = calib::kOneSigma;  // the two-sided level of every bound in the file
  std::vector<NoiseAxisRecord> axes;
  std::vector<SpecRecord> spec;
};
/// InputError naming the file for anything but a noise.json of schema 1, or for a "confidence"
/// that is not one of calib::kConfidenceLevels (a file without one is at 1σ, as every noise.json
/// was before the level could be chosen).
NoiseRecord load_noise(const std::filesystem::path& path);
/// tau_s, then <axis>_adev,<axis>_lo,<axis>_hi for every axis.
std::string allan_csv(const calib::AllanResult& r);
/// Kalibr's imu.yaml: continuous-time densities, the largest of the three axes of each triad.
std::string kalibr_yaml(const calib::AllanResult& r);
void print_summary(std::ostream& out, const calib::AllanResult& r, const std::vector<calib::SpecLine>& spec);

}  // namespace inswb::app
