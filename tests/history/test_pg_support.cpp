// The PostgreSQL test server itself (tests/support/pg_server.hpp, pg_cluster.sh): what the history
// tests rely on before they test the store.
#include <gtest/gtest.h>
#include <libpq-fe.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "pg_server.hpp"
#include "shared_data.hpp"

namespace {

using inswb::testsupport::PgServer;

struct ConnCloser {
  void operator()(PGconn* c) const { PQfinish(c); }
};
using Conn = std::unique_ptr<PGconn, ConnCloser>;

// A connection as a role, no password unless given: PGPASSWORD and the password file are kept out
// (the first by the caller's EnvUnset, the second by a passfile that does not exist).
Conn connect_as(const PgServer& pg, const std::string& user, const std::string& db,
                const std::optional<std::string>& password) {
  std::array<const char*, 8> keys{"host", "port", "user", "dbname", "passfile", "connect_timeout", nullptr, nullptr};
  std::array<const char*, 8> values{
      pg.host.c_str(), pg.port.c_str(), user.c_str(), db.c_str(), "/nonexistent/inswb.pgpass", "10", nullptr, nullptr};
  if (password) {
    keys[6] = "password";
    values[6] = password->c_str();
  }
  return Conn(PQconnectdbParams(keys.data(), values.data(), 0));
}

class EnvUnset {  // one test at a time may run in this process: restore what it found
 public:
  explicit EnvUnset(const char* name) : name_(name) {
    if (const char* v = std::getenv(name)) saved_ = v;
    ::unsetenv(name);
  }
  ~EnvUnset() {
    if (saved_) ::setenv(name_, saved_->c_str(), 1);
  }

 private:
  const char* name_;
  std::optional<std::string> saved_;
};

TEST(PgSupport, FixtureServerIsPostgres15) {
  PgServer pg;
  INSWB_REQUIRE_PG(pg);
  EXPECT_EQ(pg.host, "127.0.0.1");
  EXPECT_EQ(pg.admin_user, "inswb_admin");
  EXPECT_EQ(pg.url("lab", "history"), "postgresql://lab@127.0.0.1:" + pg.port + "/history");
  EXPECT_EQ(pg.admin_conninfo(), "host=127.0.0.1 port=" + pg.port + " user=inswb_admin dbname=postgres");
  EXPECT_EQ(inswb::testsupport::pg_value(pg, "postgres", "SELECT version()").rfind("PostgreSQL 15.", 0), 0u);
  EXPECT_EQ(inswb::testsupport::pg_value(pg, "postgres", "SHOW server_encoding"), "UTF8");
  EXPECT_EQ(inswb::testsupport::pg_value(pg, "postgres", "SELECT 1 WHERE false"), "<no row>");
  EXPECT_EQ(inswb::testsupport::pg_value(pg, "postgres", "SELECT NULL"), "<null>");
}

TEST(PgSupport, CreatedDatabaseIsEmptyAndOwnedByTheAdmin) {
  PgServer pg;
  INSWB_REQUIRE_PG(pg);
  const std::string db = inswb::testsupport::create_pg_database(pg, "PgSupport Empty-DB");
  const std::string other = inswb::testsupport::create_pg_database(pg, "PgSupport Empty-DB");
  EXPECT_NE(db, other);
  EXPECT_EQ(db.rfind("pgsupport_empty_db_", 0), 0u) << db;
  EXPECT_EQ(inswb::testsupport::pg_value(pg, db, "SELECT current_database()"), db);
  EXPECT_EQ(
      inswb::testsupport::pg_value(pg, db,
                                   "SELECT count(*) FROM pg_class c JOIN pg_namespace n ON n.oid = c.relnamespace "
                                   "WHERE n.nspname NOT IN ('pg_catalog', 'information_schema', 'pg_toast')"),
      "0");
  EXPECT_EQ(inswb::testsupport::pg_value(pg, db,
                                         "SELECT pg_get_userbyid(datdba) FROM pg_database "
                                         "WHERE datname = current_database()"),
            "inswb_admin");
  // Several statements in one call; a server error comes back as an exception with its message.
  inswb::testsupport::pg_exec(pg, db, "CREATE TABLE t (x int); INSERT INTO t VALUES (1), (2)");
  EXPECT_EQ(inswb::testsupport::pg_value(pg, db, "SELECT sum(x) FROM t"), "3");
  try {
    inswb::testsupport::pg_exec(pg, db, "SELEC 1");
    ADD_FAILURE() << "a syntax error was taken";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("syntax error"), std::string::npos) << e.what();
  }
}

TEST(PgSupport, RoleConnectsOnlyWithItsPassword) {
  PgServer pg;
  INSWB_REQUIRE_PG(pg);
  const EnvUnset no_password("PGPASSWORD");
  const std::string db = inswb::testsupport::create_pg_database(pg, "pgsupport_role");
  const std::string role = "pgsupport_writer_" + db.substr(db.find_last_of('_') + 1);
  inswb::testsupport::create_pg_role(pg, role, "first secret");
  inswb::testsupport::create_pg_role(pg, role, "s3cret 'quoted'");  // exists: only its password changes

  const Conn good = connect_as(pg, role, db, std::string("s3cret 'quoted'"));
  EXPECT_EQ(PQstatus(good.get()), CONNECTION_OK) << PQerrorMessage(good.get());
  const Conn old = connect_as(pg, role, db, std::string("first secret"));
  EXPECT_EQ(PQstatus(old.get()), CONNECTION_BAD);
  EXPECT_NE(std::string(PQerrorMessage(old.get())).find("password authentication failed"), std::string::npos)
      << PQerrorMessage(old.get());
  const Conn none = connect_as(pg, role, db, std::nullopt);
  EXPECT_EQ(PQstatus(none.get()), CONNECTION_BAD);
  // The server holds a SCRAM verifier, never the password itself.
  const std::string stored =
      inswb::testsupport::pg_value(pg, "postgres", "SELECT rolpassword FROM pg_authid WHERE rolname = '" + role + "'");
  EXPECT_EQ(stored.rfind("SCRAM-SHA-256$", 0), 0u) << stored;
  EXPECT_EQ(stored.find("s3cret"), std::string::npos);
}

struct RemovedAtExit {  // also when the test skips or throws
  std::filesystem::path dir;
  ~RemovedAtExit() {
    std::error_code ignored;
    std::filesystem::remove_all(dir, ignored);
  }
};

TEST(PgSupport, PrivateClusterKeepsItsRowsAcrossKillAndRestart) {
  const RemovedAtExit tmp{inswb::testsupport::temp_dir("pgsupport_private")};
  const auto& dir = tmp.dir;
  std::optional<PgServer> server;
  {
    inswb::testsupport::PrivatePgCluster cluster(INSWB_PG_CLUSTER_SCRIPT, dir / "pg");
    if (!cluster.available()) {
      GTEST_SKIP() << cluster.why();
    }
    const PgServer& pg = cluster.server();
    server = pg;
    std::string fixture_why;
    if (const auto fixture = inswb::testsupport::fixture_pg_server(&fixture_why)) {
      EXPECT_NE(fixture->port, pg.port);
    }

    const std::string db = inswb::testsupport::create_pg_database(pg, "pgsupport_kill");
    inswb::testsupport::pg_exec(pg, db, "CREATE TABLE t (x int); INSERT INTO t VALUES (1), (2), (3)");
    const Conn open = connect_as(pg, pg.admin_user, db, std::nullopt);
    ASSERT_EQ(PQstatus(open.get()), CONNECTION_OK) << PQerrorMessage(open.get());

    cluster.kill();
    // A client holding a connection sees it drop; a new one is refused.
    PGresult* r = PQexec(open.get(), "SELECT 1");
    EXPECT_NE(PQresultStatus(r), PGRES_TUPLES_OK);
    PQclear(r);
    EXPECT_EQ(PQstatus(open.get()), CONNECTION_BAD);
    EXPECT_THROW(inswb::testsupport::pg_value(pg, db, "SELECT 1"), std::runtime_error);

    cluster.restart();
    EXPECT_EQ(cluster.server().port, pg.port);
    EXPECT_EQ(inswb::testsupport::pg_value(pg, db, "SELECT count(*) FROM t"), "3");
  }
  // The destructor stopped the server and removed its files.
  EXPECT_THROW(inswb::testsupport::pg_value(*server, "postgres", "SELECT 1"), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(dir / "pg" / "conninfo"));
}

}  // namespace
