#pragma once
// The stages of a lab session (docs/sessions.md) and the command line each one runs.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace inswb::session {

/// In running order: a stage reads only the results of the stages before it.
/// thermal follows the calibrations at one temperature and precedes allan and align, which take its
/// model for the triads it covers; export writes the noise model (and the calibrations) into other
/// tools' files, a stage of its own so that a changed export never reruns allan or align.
enum class Stage { kAccel, kGyro, kThermal, kAllan, kAlign, kExport, kReport };
inline constexpr std::array<Stage, 7> kStages = {Stage::kAccel, Stage::kGyro,   Stage::kThermal, Stage::kAllan,
                                                 Stage::kAlign, Stage::kExport, Stage::kReport};

/// accel, gyro, thermal, allan, align, export, report: the session file's keys and the manifest's.
const char* stage_name(Stage stage);
std::optional<Stage> stage_from_name(std::string_view name);
/// "accel, gyro, thermal, allan, align, export, report", for messages.
std::string stage_list();

/// One `inswb` command line, kept in its parts so that a runner adds an option without knowing
/// where the positional arguments end: words, then the positional arguments, then the options in
/// the order they were added, then `-o OUTPUT` when there is one.
class CommandLine {
 public:
  CommandLine() = default;
  CommandLine(std::vector<std::string> words, std::vector<std::string> positional)
      : words_(std::move(words)), positional_(std::move(positional)) {}

  CommandLine& option(const std::string& flag, const std::string& value);
  CommandLine& flag(const std::string& flag);
  CommandLine& options(const std::vector<std::string>& flags_and_values);
  CommandLine& output(const std::string& path);

  /// The subcommand ("calibrate", "align" ...).
  const std::string& command() const { return words_.front(); }
  bool has_output() const { return output_.has_value(); }
  /// The words after `inswb`.
  std::vector<std::string> argv() const;

 private:
  std::vector<std::string> words_, positional_, options_;
  std::optional<std::string> output_;
};

}  // namespace inswb::session
