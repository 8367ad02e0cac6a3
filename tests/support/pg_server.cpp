#include "pg_server.hpp"

#include <libpq-fe.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace inswb::testsupport {
namespace {

const char* const kNoServer = "no PostgreSQL server for the history tests: ";

std::string trimmed(std::string text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  std::size_t first = 0;
  while (first < text.size() && std::isspace(static_cast<unsigned char>(text[first]))) ++first;
  return text.substr(first);
}

// DIR/conninfo as pg_cluster.sh writes it: one line of key=value words.
std::optional<PgServer> read_conninfo(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  if (!in || !std::getline(in, line)) return std::nullopt;
  PgServer pg;
  std::istringstream words(line);
  for (std::string word; words >> word;) {
    const auto eq = word.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = word.substr(0, eq), value = word.substr(eq + 1);
    if (key == "host") pg.host = value;
    if (key == "port") pg.port = value;
    if (key == "user") pg.admin_user = value;
  }
  if (pg.host.empty() || pg.port.empty() || pg.admin_user.empty()) return std::nullopt;
  return pg;
}

struct ConnCloser {
  void operator()(PGconn* c) const { PQfinish(c); }
};
struct ResultCloser {
  void operator()(PGresult* r) const { PQclear(r); }
};
using Conn = std::unique_ptr<PGconn, ConnCloser>;
using Result = std::unique_ptr<PGresult, ResultCloser>;

void ignore_notice(void*, const char*) {}  // "role exists, skipping" and the like stay out of the test log

Conn connect_admin(const PgServer& pg, const std::string& db) {
  const std::array<const char*, 6> keys{"host", "port", "user", "dbname", "connect_timeout", nullptr};
  const std::array<const char*, 6> values{pg.host.c_str(), pg.port.c_str(), pg.admin_user.c_str(), db.c_str(), "10",
                                          nullptr};
  Conn conn(PQconnectdbParams(keys.data(), values.data(), 0));
  if (!conn || PQstatus(conn.get()) != CONNECTION_OK) {
    throw std::runtime_error("cannot connect to " + pg.url(pg.admin_user, db) + ": " +
                             (conn ? trimmed(PQerrorMessage(conn.get())) : "out of memory"));
  }
  PQsetNoticeProcessor(conn.get(), ignore_notice, nullptr);
  return conn;
}

std::string sqlstate(const PGresult* r) {
  const char* s = PQresultErrorField(r, PG_DIAG_SQLSTATE);
  return s ? s : "";
}

bool ok(const PGresult* r) {
  const ExecStatusType st = PQresultStatus(r);
  return st == PGRES_COMMAND_OK || st == PGRES_TUPLES_OK;
}

Result exec(PGconn* conn, const std::string& db, const std::string& sql) {
  Result r(PQexec(conn, sql.c_str()));
  if (!r || !ok(r.get())) {
    throw std::runtime_error("on database " + db + ": " +
                             trimmed(r ? PQresultErrorMessage(r.get()) : PQerrorMessage(conn)));
  }
  return r;
}

std::string identifier(PGconn* conn, const std::string& name) {
  char* quoted = PQescapeIdentifier(conn, name.c_str(), name.size());
  if (!quoted) throw std::runtime_error("cannot quote " + name + ": " + trimmed(PQerrorMessage(conn)));
  std::string out(quoted);
  PQfreemem(quoted);
  return out;
}

std::string literal(PGconn* conn, const std::string& text) {
  char* quoted = PQescapeLiteral(conn, text.c_str(), text.size());
  if (!quoted) throw std::runtime_error("cannot quote a literal: " + trimmed(PQerrorMessage(conn)));
  std::string out(quoted);
  PQfreemem(quoted);
  return out;
}

// The database name: [a-z0-9_] from the hint, starting with a letter, within PostgreSQL's 63 bytes.
std::string database_name(const std::string& hint, int serial) {
  std::string base;
  for (const char c : hint) {
    const auto u = static_cast<unsigned char>(c);
    base += std::isalnum(u) ? static_cast<char>(std::tolower(u)) : '_';
  }
  if (base.empty() || !std::isalpha(static_cast<unsigned char>(base[0]))) base = "db_" + base;
  const std::string suffix = "_" + std::to_string(serial) + "_" + std::to_string(::getpid());
  return base.substr(0, 63 - suffix.size()) + suffix;
}

std::string shell_quoted(const std::string& word) {
  std::string out = "'";
  for (const char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

std::string PgServer::admin_conninfo() const {
  return "host=" + host + " port=" + port + " user=" + admin_user + " dbname=postgres";
}

std::string PgServer::url(const std::string& user, const std::string& db) const {
  return "postgresql://" + user + "@" + host + ":" + port + "/" + db;
}

bool pg_required() {
  const char* ci = std::getenv("CI");
  return ci && std::string(ci) == "true";
}

std::optional<PgServer> fixture_pg_server(std::string* why) {
  const std::string in_ci = pg_required() ? " (CI=true: the history tests must run there)" : "";
  const char* dir = std::getenv("INSWB_TEST_PG_DIR");
  if (!dir || !*dir) {
    if (why) {
      *why = kNoServer +
             std::string(
                 "INSWB_TEST_PG_DIR is not set (ctest's pg.start sets it; by hand: bash "
                 "tests/support/pg_cluster.sh start DIR, then INSWB_TEST_PG_DIR=DIR)") +
             in_ci;
    }
    return std::nullopt;
  }
  const std::filesystem::path file = std::filesystem::path(dir) / "conninfo";
  auto pg = read_conninfo(file);
  if (!pg && why) {
    *why = kNoServer + file.string() +
           " is missing or unreadable (pg.start found no server binaries: scripts/setup.sh installs postgresql)" +
           in_ci;
  }
  return pg;
}

std::string create_pg_database(const PgServer& pg, const std::string& hint) {
  static std::atomic<int> serial{0};
  Conn conn = connect_admin(pg, "postgres");
  // pids repeat (pid_max may be 32768) across the processes of one ctest run against one cluster.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string name = database_name(hint, ++serial);
    const std::string sql = "CREATE DATABASE " + identifier(conn.get(), name) + " TEMPLATE template0";
    Result r(PQexec(conn.get(), sql.c_str()));
    if (r && ok(r.get())) return name;
    if (!r || sqlstate(r.get()) != "42P04") {  // 42P04: duplicate_database
      throw std::runtime_error("cannot create database " + name + ": " +
                               trimmed(r ? PQresultErrorMessage(r.get()) : PQerrorMessage(conn.get())));
    }
  }
  throw std::runtime_error("cannot find a free database name for " + hint);
}

void pg_exec(const PgServer& pg, const std::string& db, const std::string& sql) {
  Conn conn = connect_admin(pg, db);
  exec(conn.get(), db, sql);
}

std::string pg_value(const PgServer& pg, const std::string& db, const std::string& sql) {
  Conn conn = connect_admin(pg, db);
  const Result r = exec(conn.get(), db, sql);
  if (PQntuples(r.get()) == 0 || PQnfields(r.get()) == 0) return "<no row>";
  if (PQgetisnull(r.get(), 0, 0)) return "<null>";
  return PQgetvalue(r.get(), 0, 0);
}

void create_pg_role(const PgServer& pg, const std::string& role, const std::string& password) {
  Conn conn = connect_admin(pg, "postgres");
  char* verifier = PQencryptPasswordConn(conn.get(), password.c_str(), role.c_str(), "scram-sha-256");
  if (!verifier) throw std::runtime_error("cannot hash the password of " + role + ": " + PQerrorMessage(conn.get()));
  const std::string secret = literal(conn.get(), verifier);
  PQfreemem(verifier);
  const std::string name = identifier(conn.get(), role);
  Result created(PQexec(conn.get(), ("CREATE ROLE " + name + " LOGIN PASSWORD " + secret).c_str()));
  if (created && ok(created.get())) return;
  // 42710 duplicate_object; 23505 when another process creates the same role at the same moment.
  const std::string state = created ? sqlstate(created.get()) : "";
  if (state != "42710" && state != "23505") {
    throw std::runtime_error("cannot create role " + role + ": " +
                             trimmed(created ? PQresultErrorMessage(created.get()) : PQerrorMessage(conn.get())));
  }
  exec(conn.get(), "postgres", "ALTER ROLE " + name + " WITH LOGIN PASSWORD " + secret);
}

PrivatePgCluster::PrivatePgCluster(std::filesystem::path script, std::filesystem::path dir)
    : script_(std::move(script)), dir_(std::move(dir)) {
  const std::string said = run("start");
  server_ = read_conninfo(dir_ / "conninfo");
  if (!server_) {
    std::string said_why = trimmed(said);
    if (said_why.rfind("pg_cluster: ", 0) == 0) said_why.erase(0, 12);
    why_ = kNoServer + said_why;
  }
}

PrivatePgCluster::~PrivatePgCluster() {
  try {
    run("stop");
  } catch (const std::exception& e) {
    ADD_FAILURE() << e.what();  // a server left running would outlive the test
  }
}

const PgServer& PrivatePgCluster::server() const {
  if (!server_) throw std::logic_error("PrivatePgCluster::server() without a server: " + why_);
  return *server_;
}

void PrivatePgCluster::kill() { run("kill"); }

void PrivatePgCluster::restart() { run("restart"); }

std::string PrivatePgCluster::run(const std::string& action) const {
  const std::string command =
      "bash " + shell_quoted(script_.string()) + " " + action + " " + shell_quoted(dir_.string()) + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot run " + command);
  std::string output;
  std::array<char, 4096> chunk{};
  for (std::size_t n; (n = std::fread(chunk.data(), 1, chunk.size(), pipe)) > 0;) output.append(chunk.data(), n);
  const int status = ::pclose(pipe);
  if (status != 0) {
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    throw std::runtime_error("pg_cluster.sh " + action + " " + dir_.string() + " failed (exit " + std::to_string(code) +
                             "): " + trimmed(output));
  }
  return output;
}

}  // namespace inswb::testsupport
