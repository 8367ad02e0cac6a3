#pragma once
// The fine filter's sensor model from what is known about the unit (docs/alignment.md "Inputs"):
// the Allan analysis (noise.json), the calibration's σ, the spec sheet, the log itself and, as the
// last resort, the sensor grade, in that order. Like KF-GINS building Q from the noise figures,
// align builds its own FineModel here so the rule is tested where it lives.
#include <inswb/align/fine.hpp>
#include <inswb/align/noise_estimate.hpp>
#include <inswb/devices/calibration.hpp>
#include <inswb/devices/device_profile.hpp>
#include <inswb/devices/grade.hpp>
#include <optional>
#include <string>
#include <vector>

namespace inswb::align {

// kFlickerBiasFactor (fine.hpp): the bias prior's allowance for a flicker floor.
/// The scale-factor prior when no calibration gives one (1000 ppm).
inline constexpr double kDefaultScaleSigma = 1e-3;

/// One noise term of one axis as the Allan analysis gave it (noise.json).
struct MeasuredTerm {
  double value = 0.0;
  double hi = 0.0;           // upper 68 % bound
  bool identifiable = true;  // false: the log could not resolve it, `hi` bounds it
};
struct MeasuredAxis {
  Triad triad = Triad::kGyro;
  MeasuredTerm white;             // rad/s/√Hz or m/s²/√Hz
  MeasuredTerm bias_instability;  // rad/s or m/s²
};
/// What the Allan analysis measured, axis by axis.
struct MeasuredNoise {
  std::vector<MeasuredAxis> axes;
  /// The triad's figure: RMS over its axes, a term the log could not resolve entering through
  /// its upper bound (conservative); 0 when no axis of the triad was analysed.
  double white(Triad triad) const;
  double bias_instability(Triad triad) const;
};

/// What the unit's history measured (docs/sessions.md): the turn-on repeatability of each triad's
/// bias from its sessions' calibrations (RMS over the axes) and its 68 % upper bound.
struct UnitRepeatability {
  double gyro_bias = 0.0, gyro_bias_hi = 0.0;    // rad/s; 0: not measured
  double accel_bias = 0.0, accel_bias_hi = 0.0;  // m/s²
  std::size_t gyro_sessions = 0, accel_sessions = 0;
};
/// Fewer sessions than this leave the repeatability too loosely known to replace the rule.
inline constexpr std::size_t kMinHistorySessions = 5;

/// Everything known about the unit's noise and residual biases; each figure may be absent.
struct NoiseDescription {
  std::optional<MeasuredNoise> measured;       // noise.json
  std::optional<DeviceProfile> profile;        // spec sheet and grade
  std::vector<TriadCalibration> calibrations;  // their bias and scale-factor σ
  std::optional<LogNoise> log_noise;           // the white noise estimated from the log itself
  std::optional<Grade> grade;                  // given by the user: typical bias figures
  std::optional<UnitRepeatability> history;    // the unit's measured turn-on repeatability
  /// True when neither noise.json nor the spec sheet gives a triad's white noise, so the log's
  /// own estimate is needed.
  bool needs_log_noise() const;
};

/// The model and where each of its figures came from.
struct SourcedFineModel {
  FineModel model;
  std::string gyro_white_source, accel_white_source, gyro_bias_source, accel_bias_source;
  /// True when the gyro bias prior fell back to the consumer grade because nothing else was known.
  bool gyro_bias_defaulted = false;
  /// One line naming every source, for the result file and the console.
  std::string summary() const;
};

/// White noise and bias instability B from noise.json, else the profile, else (white noise) the
/// estimate from the log. The bias prior, with a calibration and a history of at least
/// kMinHistorySessions sessions: √(σ² + 2 R²), σ the calibration's bias σ and R the upper 68 %
/// bound of the unit's turn-on repeatability (the calibration and the alignment are two draws of
/// the turn-on bias, so their difference scatters by √2 R; the bound because R is itself
/// estimated from a few sessions). Otherwise √(σ² + (2.5 B)²) with σ the calibration's bias σ,
/// else the profile's turn-on repeatability; when none of these gives a figure, the grade's typical
/// turn-on bias (the given grade, else the profile's, else consumer: the widest). The scale-factor
/// prior: the calibration's σ, else 1000 ppm. InputError when a triad's white noise is unknown.
SourcedFineModel fine_model(const NoiseDescription& noise);

}  // namespace inswb::align
