// `inswb run SESSION.yaml -o DIR` and `inswb demo [-o DIR]` (docs/sessions.md): the command line
// of the session runner (app/session), which runs each stage through the in-process CLI.
#include <inswb/app/allan_output.hpp>
#include <inswb/devices/error.hpp>
#include <inswb/session/history_store.hpp>
#include <inswb/session/run.hpp>
#include <memory>

#include "commands.hpp"
#include "session_yaml.hpp"

namespace inswb::app::detail {
namespace {

namespace fs = std::filesystem;
using session::Stage;

struct RunArgs {
  std::string session, out_dir, only, from, junit, db;
  std::optional<std::string> confidence;  // the allan stage's level over the session file's
  bool force = false, fail_on_spec = false, no_db = false;
  bool only_given = false, from_given = false;  // `--only ''` is a mistake, not "no --only"
};

std::optional<Stage> stage_word(const std::string& word, bool given, const char* option) {
  if (given && word.empty())
    throw InputError(std::string(option) + " needs a stage name (" + session::stage_list() + ")");
  if (word.empty()) return std::nullopt;
  if (const auto s = session::stage_from_name(word)) return s;
  throw InputError(std::string(option) + " '" + word + "' is not one of: " + session::stage_list());
}

session::RunOptions run_options(const RunArgs& a) {
  session::RunOptions o;
  o.only = stage_word(a.only, a.only_given, "--only");
  o.from = stage_word(a.from, a.from_given, "--from");
  if (o.only && o.from) throw InputError("give --only or --from, not both");
  o.force = a.force;
  o.fail_on_spec = a.fail_on_spec;
  o.junit = a.junit;
  o.record_history = !a.no_db;
  if (o.record_history) o.history = session::history_location(a.db);
  return o;
}

int run_session(const RunArgs& a, std::ostream& out, std::ostream& err) {
  const session::RunOptions options = run_options(a);
  const fs::path dir = fs::absolute(a.out_dir).lexically_normal();
  SessionOverrides overrides;
  if (a.confidence) overrides.allan_confidence = confidence_option(*a.confidence);
  const session::Session s = load_session(a.session, dir, overrides);
  return session::run_session(s, dir, options, run_stage, out, err);
}

// The options `run` and `demo` share.
void add_session_options(CLI::App& cmd, RunArgs& a) {
  cmd.add_flag("--force", a.force, "re-run the selected stages even when nothing changed");
  cmd.add_option("--junit", a.junit, "write the stages' verdicts and the spec checks as JUnit XML");
  cmd.add_option("--db", a.db,
                 "history: a SQLite file or a postgresql:// URL or libpq key=value string (default: $INSWB_HISTORY_DB, "
                 "else ~/.local/share/inswb/history.sqlite)");
  cmd.add_flag("--no-db", a.no_db, "do not record the session in the history");
  cmd.add_option("--confidence", a.confidence,
                 "level of the allan stage's bounds and spec verdicts, over the session file's: 0.68 (1 sigma), 0.90, "
                 "0.95, 0.99");
}

}  // namespace

Runner add_run_command(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run", "a lab session: every stage of one unit from a session file, incremental (docs/sessions.md)");
  cmd->add_option("SESSION", a->session, "session YAML (docs/sessions.md)")->required();
  cmd->add_option("-o,--output", a->out_dir, "output folder: results, manifest.json, report.pdf")->required();
  add_session_options(*cmd, *a);
  cmd->add_option("--only", a->only, "run only this stage (accel, gyro, thermal, allan, align, export, report)")
      ->each([a](const std::string&) { a->only_given = true; });
  cmd->add_option("--from", a->from, "run this stage and the ones after it")->each([a](const std::string&) {
    a->from_given = true;
  });
  cmd->add_flag("--fail-on-spec", a->fail_on_spec, "exit with 4 when a spec check fails");
  return [a](std::ostream& out, std::ostream& err) { return run_session(*a, out, err); };
}

Runner add_demo_command(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  a->session = (fs::path(INSWB_SOURCE_DIR) / "datasets/demo/session.yaml").string();
  a->out_dir = "out/demo";
  CLI::App* cmd =
      app.add_subcommand("demo", "the bundled demo session: simulate one IMU500, run the three stages and the report");
  cmd->add_option("-o,--output", a->out_dir, "output folder (default out/demo)");
  cmd->add_option("--session", a->session,
                  "the demo's session file (default: datasets/demo/session.yaml of the source tree)");
  add_session_options(*cmd, *a);
  return [a](std::ostream& out, std::ostream& err) { return run_session(*a, out, err); };
}

}  // namespace inswb::app::detail
