#pragma once
// The documented exit codes (DESIGN "Command line and files", docs/cli.md).
namespace inswb::app {

enum ExitCode : int {
  kExitOk = 0,
  kExitUsage = 1,          // command-line syntax
  kExitBadInput = 2,       // unreadable or malformed input, failed input checks
  kExitNotEnoughData = 3,  // too short, not converged, not observable
  kExitSpecFailed = 4,     // spec check failed (--fail-on-spec)
  kExitInternal = 5,       // a bug: please report
  kExitInterrupted = 130,  // Ctrl-C or SIGTERM: nothing written, earlier results untouched (128 + SIGINT)
};

}  // namespace inswb::app
