#include <algorithm>
#include <filesystem>
#include <inswb/devices/error.hpp>
#include <inswb/rotation_table/plan.hpp>

namespace inswb::rotation_table {

std::vector<std::size_t> match_logs(const TablePlan& plan, const std::vector<std::string>& logs,
                                    const std::string& plan_file) {
  if (logs.size() != plan.runs.size())
    throw InputError(plan_file, 0, 0,
                     "the plan has " + std::to_string(plan.runs.size()) + " runs but " + std::to_string(logs.size()) +
                         " logs were given");
  std::vector<std::size_t> run_of_log(logs.size());
  const bool named =
      std::all_of(plan.runs.begin(), plan.runs.end(), [](const TablePlanRun& r) { return !r.log.empty(); });
  for (std::size_t i = 0; i < logs.size(); ++i) {
    run_of_log[i] = i;
    if (!named) continue;
    const std::filesystem::path base = std::filesystem::path(logs[i]).filename();
    const auto it = std::find_if(plan.runs.begin(), plan.runs.end(), [&](const TablePlanRun& r) {
      return std::filesystem::path(r.log).filename() == base;
    });
    if (it == plan.runs.end()) throw InputError(logs[i], 0, 0, "no run of the plan names this log");
    run_of_log[i] = static_cast<std::size_t>(it - plan.runs.begin());
  }
  return run_of_log;
}

}  // namespace inswb::rotation_table
