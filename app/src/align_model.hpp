#pragma once
// Private: the fine filter's sensor model from what the earlier stages wrote (noise.json, the
// calibration files) or, without them, from the device profile (docs/alignment.md "Inputs").
#include <optional>
#include <string>
#include <vector>

#include <inswb/align/fine.hpp>
#include <inswb/align/noise_estimate.hpp>
#include <inswb/app/calibration_io.hpp>
#include <inswb/devices/device_profile.hpp>

namespace inswb::app::detail {

/// Per triad, the RMS over its axes of the fitted white noise and bias instability in noise.json;
/// a term the Allan analysis could not resolve enters through its upper bound (conservative).
struct NoiseFile {
  double gyro_white = 0.0, gyro_bias_instability = 0.0;
  double accel_white = 0.0, accel_bias_instability = 0.0;
};
/// InputError naming the file for anything but an inswb noise.json of schema 1.
NoiseFile load_noise_file(const std::string& path);

struct ModelSources {
  std::optional<NoiseFile> noise;
  std::optional<DeviceProfile> profile;
  std::vector<LoadedCalibration> calibrations;
  std::optional<align::LogNoise> log_noise;   // the white noise estimated from the log itself
  std::string grade;                          // --grade: typical bias figures when nothing else gives one
};

/// White noise and bias instability B from noise.json, else the profile, else (white noise) the
/// estimate from the log. The prior of the residual bias: √(σ² + (2.5 B)²) with σ the
/// calibration's bias σ, else the profile's repeatability; when none of these gives a figure, the
/// grade's typical turn-on bias (--grade, else the profile's grade, else consumer: the widest).
/// The scale-factor prior: the calibration's σ, else 1000 ppm.
align::FineModel fine_model(const ModelSources& sources);
/// The model and where each of its figures came from.
struct ModelWithSources {
  align::FineModel model;
  std::string gyro_white_source, accel_white_source, gyro_bias_source, accel_bias_source;
};
ModelWithSources fine_model_with_sources(const ModelSources& sources);
/// Where each number came from, for the result file and the console.
std::string model_source_summary(const ModelWithSources& model);

}  // namespace inswb::app::detail
