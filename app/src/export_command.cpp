// placeholder: being written (issue 28's `inswb export`)
#include <stdexcept>

#include "commands.hpp"

namespace inswb::app::detail {

Runner add_export_command(CLI::App& app) {
  app.add_subcommand("export", "noise figures and calibration into another tool's file (being written)");
  return [](std::ostream&, std::ostream&) -> int { throw std::logic_error("inswb export: not built yet"); };
}

}  // namespace inswb::app::detail
