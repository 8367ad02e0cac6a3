#pragma once
// Private: one function per subcommand; each returns an exit code.
#include <CLI/CLI.hpp>

#include <functional>
#include <iosfwd>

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

}  // namespace inswb::app::detail
