#pragma once
// Runs the inswb command line in-process for the app tests, and reads what it wrote.
#include <filesystem>
#include <fstream>
#include <inswb/app/cli.hpp>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace inswb::app {

struct CliRun {
  int code = -1;
  std::string out, err;
};

inline CliRun inswb(std::vector<std::string> args) {
  args.insert(args.begin(), "inswb");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  CliRun r;
  r.code = run_cli(static_cast<int>(argv.size()), argv.data(), out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

/// A result file written by a command.
inline nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

}  // namespace inswb::app
