#pragma once
// Private: one function per subcommand; each returns an exit code.
#include <CLI/CLI.hpp>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace inswb::app::detail {

using Runner = std::function<int(std::ostream& out, std::ostream& err)>;

/// Registers the subcommand on `app` and returns what runs it once parsed.
Runner add_inspect_command(CLI::App& app);
Runner add_simulate_command(CLI::App& app);
Runner add_allan_command(CLI::App& app);
Runner add_calibrate_command(CLI::App& app);
Runner add_apply_command(CLI::App& app);
Runner add_align_command(CLI::App& app);
Runner add_report_command(CLI::App& app);
Runner add_run_command(CLI::App& app);
Runner add_demo_command(CLI::App& app);
Runner add_history_command(CLI::App& app);
Runner add_export_command(CLI::App& app);

/// One subcommand in-process, as `inswb ARGS...` would run it, with the same exit codes and
/// messages, but without installing the interrupt handlers again (the caller holds them).
int run_stage(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace inswb::app::detail
