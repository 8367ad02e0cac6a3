#include <inswb/session/stage.hpp>

namespace inswb::session {

const char* stage_name(Stage stage) {
  switch (stage) {
    case Stage::kAccel:
      return "accel";
    case Stage::kGyro:
      return "gyro";
    case Stage::kThermal:
      return "thermal";
    case Stage::kAllan:
      return "allan";
    case Stage::kAlign:
      return "align";
    case Stage::kExport:
      return "export";
    case Stage::kReport:
      return "report";
  }
  return "?";
}

std::optional<Stage> stage_from_name(std::string_view name) {
  for (const Stage s : kStages)
    if (name == stage_name(s)) return s;
  return std::nullopt;
}

std::string stage_list() {
  std::string list;
  for (const Stage s : kStages) list += (list.empty() ? "" : ", ") + std::string(stage_name(s));
  return list;
}

CommandLine& CommandLine::option(const std::string& flag, const std::string& value) {
  options_.insert(options_.end(), {flag, value});
  return *this;
}

CommandLine& CommandLine::flag(const std::string& flag) {
  options_.push_back(flag);
  return *this;
}

CommandLine& CommandLine::options(const std::vector<std::string>& flags_and_values) {
  options_.insert(options_.end(), flags_and_values.begin(), flags_and_values.end());
  return *this;
}

CommandLine& CommandLine::output(const std::string& path) {
  output_ = path;
  return *this;
}

std::vector<std::string> CommandLine::argv() const {
  std::vector<std::string> a = words_;
  a.insert(a.end(), positional_.begin(), positional_.end());
  a.insert(a.end(), options_.begin(), options_.end());
  if (output_) a.insert(a.end(), {"-o", *output_});
  return a;
}

}  // namespace inswb::session
