#pragma once
// Private: the fine filter's sensor model from what the earlier stages wrote (noise.json, the
// calibration files) or, without them, from the device profile (docs/alignment.md "Inputs").
#include <optional>
#include <string>
#include <vector>

#include <inswb/align/fine.hpp>
#include <inswb/app/calibration_io.hpp>
#include <inswb/devices/device_profile.hpp>

namespace inswb::app::detail {

/// Per triad, the RMS over its axes of the fitted white noise and bias instability in noise.json.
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
};

/// White noise and bias instability B from noise.json, else the profile. The prior of the
/// residual bias: √(σ² + (2.5 B)²) with σ the calibration's bias σ, else the profile's
/// repeatability (0 when not stated). The scale-factor prior: the calibration's σ, else 1000 ppm.
/// InputError when a density or every bias figure is unknown.
align::FineModel fine_model(const ModelSources& sources);
/// Where each number came from, for the result file.
std::string model_source_summary(const ModelSources& sources);

}  // namespace inswb::app::detail
