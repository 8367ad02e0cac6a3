#pragma once
// The `inswb` command line (docs/cli.md). run_cli catches the project's errors and returns the
// documented exit codes; nothing below it calls exit().
#include <iosfwd>

namespace inswb::app {

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace inswb::app
