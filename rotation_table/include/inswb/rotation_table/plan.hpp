#pragma once
// An EVO-20M session plan (docs/table.md "Plan"): the runs, each with its mounting and segments
// and, optionally, the log it belongs to; the table's zero azimuth when it is known. Parsed from
// YAML in app/.
#include <inswb/rotation_table/table.hpp>
#include <string>
#include <vector>

namespace inswb::rotation_table {

struct TablePlanRun {
  std::string name;
  std::string log;  // file name as given in the plan, may be empty
  TableRun run;
};

struct TablePlan {
  bool azimuth_known = false;
  std::vector<TablePlanRun> runs;
};

/// The plan run of each log: by the plan's `log` names (file name only) when every run has one,
/// else in order. InputError naming `plan_file` when the counts differ, or a log no run names.
std::vector<std::size_t> match_logs(const TablePlan& plan, const std::vector<std::string>& logs,
                                    const std::string& plan_file);

}  // namespace inswb::rotation_table
