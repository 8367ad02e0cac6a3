#pragma once
// The PostgreSQL server of the history tests: the throwaway cluster that ctest's pg.start fixture
// starts on loopback (tests/support/pg_cluster.sh), or a private one for the tests that kill theirs.
// Without server binaries the tests skip with a message, except under CI=true, where they fail
// (DESIGN "Real data" treats the server as the data is treated).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

namespace inswb::testsupport {

struct PgServer {
  std::string host, port, admin_user;
  /// libpq keywords for the admin on database `postgres`.
  std::string admin_conninfo() const;
  /// postgresql://user@host:port/db (no password: the role's comes from libpq's own mechanisms).
  std::string url(const std::string& user, const std::string& db) const;
};

/// True when $CI is "true": a missing server fails the test instead of skipping it.
bool pg_required();

/// The server ctest's pg.start fixture started ($INSWB_TEST_PG_DIR/conninfo), or nullopt with *why
/// said ("no PostgreSQL server for the history tests: <reason>"). A conninfo whose server does not
/// answer is returned all the same: the fixture promised a server, so the test fails on connecting.
std::optional<PgServer> fixture_pg_server(std::string* why);

/// A fresh empty database owned by the admin, named from the hint (lower case, [a-z0-9_]), a
/// counter and the pid; returns its name.
std::string create_pg_database(const PgServer& pg, const std::string& hint);
/// Runs SQL (several statements allowed) on database db as the admin; throws std::runtime_error
/// with the server's message.
void pg_exec(const PgServer& pg, const std::string& db, const std::string& sql);
/// The first column of the first row as text ("<no row>" when none, "<null>" for NULL); throws
/// like pg_exec.
std::string pg_value(const PgServer& pg, const std::string& db, const std::string& sql);
/// A role with LOGIN and this password (created if missing, password set otherwise). The server is
/// sent a SCRAM verifier, never the password itself (its log shows no plain password either).
void create_pg_role(const PgServer& pg, const std::string& role, const std::string& password);

/// A private cluster for the tests that stop or kill their server: started in `dir` by
/// pg_cluster.sh (`script`: INSWB_PG_CLUSTER_SCRIPT), stopped by the destructor, also when the test
/// fails. available() is false (why() says) when no server binaries exist; any other failure to
/// start, and a missing server under CI=true, throws std::runtime_error with the script's output.
class PrivatePgCluster {
 public:
  PrivatePgCluster(std::filesystem::path script, std::filesystem::path dir);
  ~PrivatePgCluster();
  PrivatePgCluster(const PrivatePgCluster&) = delete;
  PrivatePgCluster& operator=(const PrivatePgCluster&) = delete;

  bool available() const { return server_.has_value(); }
  const std::string& why() const { return why_; }
  const PgServer& server() const;
  /// The postmaster and its backends SIGKILLed: clients see their connection drop, the data stays.
  void kill();
  /// Started again on the same port and data (crash recovery after kill()).
  void restart();

 private:
  std::string run(const std::string& action) const;  // throws with the script's output
  std::filesystem::path script_, dir_;
  std::optional<PgServer> server_;
  std::string why_;
};

}  // namespace inswb::testsupport

// A macro: GTEST_SKIP and FAIL only return from the test body itself.
#define INSWB_REQUIRE_PG(var)                                                       \
  do {                                                                              \
    std::string inswb_pg_why_;                                                      \
    const auto inswb_pg_ = ::inswb::testsupport::fixture_pg_server(&inswb_pg_why_); \
    if (!inswb_pg_) {                                                               \
      if (::inswb::testsupport::pg_required()) {                                    \
        FAIL() << inswb_pg_why_;                                                    \
      }                                                                             \
      GTEST_SKIP() << inswb_pg_why_;                                                \
    }                                                                               \
    (var) = *inswb_pg_;                                                             \
  } while (false)
