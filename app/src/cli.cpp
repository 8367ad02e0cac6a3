#include <inswb/app/cli.hpp>
#include <inswb/app/exit_codes.hpp>
#include <inswb/app/json_io.hpp>
#include <inswb/devices/error.hpp>

#include <new>
#include <ostream>

#include "commands.hpp"
#include "interrupt.hpp"

namespace inswb::app {

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"inswb: INS calibration and characterization workbench", "inswb"};
  app.set_version_flag("--version", std::string("inswb ") + version());
  app.require_subcommand(1);
  const detail::Runner inspect = detail::add_inspect_command(app);
  const detail::Runner simulate = detail::add_simulate_command(app);
  const detail::Runner allan = detail::add_allan_command(app);
  const detail::Runner calibrate = detail::add_calibrate_command(app);
  const detail::Runner apply = detail::add_apply_command(app);
  const detail::Runner align = detail::add_align_command(app);
  const detail::Runner report = detail::add_report_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = e.get_exit_code();
    if (code == 0) {  // --help, --version
      out << (dynamic_cast<const CLI::CallForVersion*>(&e) ? std::string(e.what()) + "\n" : app.help());
      return kExitOk;
    }
    err << "inswb: " << e.what() << "\n" << "run 'inswb --help' for usage\n";
    return kExitUsage;
  }
  detail::InterruptGuard guard;  // one interrupt policy for every command
  try {
    if (app.got_subcommand("inspect")) return inspect(out, err);
    if (app.got_subcommand("simulate")) return simulate(out, err);
    if (app.got_subcommand("allan")) return allan(out, err);
    if (app.got_subcommand("calibrate")) return calibrate(out, err);
    if (app.got_subcommand("apply")) return apply(out, err);
    if (app.got_subcommand("align")) return align(out, err);
    if (app.got_subcommand("report")) return report(out, err);
    err << "inswb: no subcommand\n";
    return kExitUsage;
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

}  // namespace inswb::app
