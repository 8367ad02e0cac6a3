#include <inswb/app/cli.hpp>
#include <inswb/app/exit_codes.hpp>
#include <inswb/app/json_io.hpp>
#include <inswb/devices/error.hpp>
#include <new>
#include <ostream>

#include "commands.hpp"
#include "interrupt.hpp"

namespace inswb::app {
namespace detail {
namespace {

// Every subcommand on `app`; the runner of the one that was parsed is picked after parsing.
std::vector<std::pair<std::string, Runner>> add_commands(CLI::App& app) {
  return {{"inspect", add_inspect_command(app)}, {"simulate", add_simulate_command(app)},
          {"allan", add_allan_command(app)},     {"calibrate", add_calibrate_command(app)},
          {"apply", add_apply_command(app)},     {"align", add_align_command(app)},
          {"report", add_report_command(app)},   {"run", add_run_command(app)},
          {"demo", add_demo_command(app)},       {"history", add_history_command(app)},
          {"export", add_export_command(app)}};
}

// The project's exceptions → the documented exit codes, with one line on `err`.
int exit_code_of(std::exception_ptr e, std::ostream& err) {
  try {
    std::rethrow_exception(e);
  } catch (const Cancelled&) {
    err << "inswb: interrupted: nothing written\n";
    return kExitInterrupted;
  } catch (const InputError& e) {
    err << "inswb: error: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const InsufficientDataError& e) {
    err << "inswb: not enough data: " << e.what() << '\n';
    return kExitNotEnoughData;
  } catch (const std::bad_alloc&) {
    err << "inswb: error: out of memory: the input (or what it asks for) is larger than this machine can hold\n";
    return kExitBadInput;
  } catch (const std::filesystem::filesystem_error& e) {
    err << "inswb: error: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    err << "inswb: internal error (please report): " << e.what() << '\n';
    return kExitInternal;
  }
}

// Parses `argv` into a fresh command tree; `code` is set when parsing ends the run (help, usage).
struct Parsed {
  CLI::App app{"inswb: INS calibration and characterization workbench", "inswb"};
  std::vector<std::pair<std::string, Runner>> runners;
  std::optional<int> code;
};

std::unique_ptr<Parsed> parse(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  auto p = std::make_unique<Parsed>();
  p->app.set_version_flag("--version", std::string("inswb ") + version());
  p->app.require_subcommand(1);
  p->runners = add_commands(p->app);
  try {
    p->app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) {  // --help, --version
      out << (dynamic_cast<const CLI::CallForVersion*>(&e) ? std::string(e.what()) + "\n" : p->app.help());
      p->code = kExitOk;
    } else {
      err << "inswb: " << e.what() << "\n"
          << "run 'inswb --help' for usage\n";
      p->code = kExitUsage;
    }
  }
  return p;
}

int dispatch(const Parsed& p, std::ostream& out, std::ostream& err) {
  try {
    for (const auto& [name, runner] : p.runners)
      if (p.app.got_subcommand(name)) return runner(out, err);
    err << "inswb: no subcommand\n";
    return kExitUsage;
  } catch (...) {
    return exit_code_of(std::current_exception(), err);
  }
}

}  // namespace

int run_stage(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::vector<const char*> argv = {"inswb"};
  for (const auto& a : args) argv.push_back(a.c_str());
  const auto p = parse(static_cast<int>(argv.size()), argv.data(), out, err);
  return p->code ? *p->code : dispatch(*p, out, err);
}

}  // namespace detail

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  const auto p = detail::parse(argc, argv, out, err);
  if (p->code) return *p->code;
  detail::InterruptGuard guard;  // one interrupt policy for every command
  return detail::dispatch(*p, out, err);
}

}  // namespace inswb::app
