// One libpq connection of the PostgreSQL history (pg_connection.hpp).
#include "pg_connection.hpp"

#include <poll.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <inswb/session/history_store.hpp>

namespace inswb::session::detail {
namespace {

// Every statement of the history takes milliseconds (a unit's 20 000 sessions read in about a
// second); a server silent this long is not answering: the statement fails, the record waits.
constexpr std::chrono::seconds kAnswerTimeout{60};

}  // namespace

std::string one_line(const std::string& s) {
  std::string out, line;
  const auto flush = [&] {
    const std::size_t a = line.find_first_not_of(" \t"), b = line.find_last_not_of(" \t");
    if (a != std::string::npos) out += (out.empty() ? "" : " ") + line.substr(a, b - a + 1);
    line.clear();
  };
  for (const char c : s) c == '\n' ? flush() : void(line += c);
  flush();
  return out;
}

std::string PgResult::text(int row, int col) const {
  if (PQgetisnull(r_, row, col)) return "";
  return std::string(PQgetvalue(r_, row, col), static_cast<std::size_t>(PQgetlength(r_, row, col)));
}
long long PgResult::integer(int row, int col) const { return std::strtoll(PQgetvalue(r_, row, col), nullptr, 10); }
double PgResult::real(int row, int col) const { return std::strtod(PQgetvalue(r_, row, col), nullptr); }

namespace {

// True when the string names a service (or $PGSERVICE does): its file's settings then stand.
bool uses_service(const std::string& conninfo) {
  if (const char* e = std::getenv("PGSERVICE"); e && *e) return true;
  char* error = nullptr;
  PQconninfoOption* parsed = PQconninfoParse(conninfo.c_str(), &error);
  PQfreemem(error);
  bool service = false;
  for (const PQconninfoOption* o = parsed; o && o->keyword; ++o)
    if (std::string(o->keyword) == "service" && o->val && *o->val) service = true;
  PQconninfoFree(parsed);
  return service;
}

}  // namespace

PgConnection::PgConnection(const std::string& conninfo, const std::string& shown) : shown_(shown) {
  // Our defaults before the user's string (dbname, expanded), so that it and the environment win;
  // none where a service file speaks, whose settings libpq only applies to keys still unset:
  // tcp_user_timeout fails a send the network lost within 30 s, not TCP's 15 minutes; keepalives
  // find a peer that vanished while we wait; the server gives up a lock or a statement before our
  // own 60 s deadline, so that it stops too and its answer says why.
  std::vector<const char*> keys = {"fallback_application_name"}, values = {"inswb"};
  if (!uses_service(conninfo)) {
    keys.insert(keys.end(), {"tcp_user_timeout", "keepalives_idle", "keepalives_interval", "keepalives_count"});
    values.insert(values.end(), {"30000", "10", "5", "3"});
    if (!std::getenv("PGCONNECT_TIMEOUT")) {
      keys.push_back("connect_timeout");  // a server that does not answer is "unreachable" within 10 s
      values.push_back("10");
    }
    if (!std::getenv("PGOPTIONS")) {
      keys.push_back("options");
      values.push_back("-c lock_timeout=45s -c statement_timeout=50s");
    }
  }
  keys.push_back("dbname");
  values.push_back(conninfo.c_str());
  // After the string: every text is UTF-8 both ways, set in the startup packet (no round trip
  // without a deadline); doubles as their shortest exact text whatever the server sets (PG 12+).
  keys.push_back("client_encoding");
  values.push_back("UTF8");
  keys.push_back(nullptr);
  values.push_back(nullptr);
  conn_ = PQconnectdbParams(keys.data(), values.data(), 1);
  if (!conn_ || PQstatus(conn_) != CONNECTION_OK) {
    const std::string why = conn_ ? one_line(PQerrorMessage(conn_)) : "out of memory";
    PQfinish(conn_);
    conn_ = nullptr;
    throw HistoryUnavailable(shown_, 0, 0, "history: cannot connect: " + why);
  }
  try {
    exec("SET extra_float_digits = 3");
  } catch (...) {  // no destructor runs for a constructor that throws
    PQfinish(conn_);
    conn_ = nullptr;
    throw;
  }
}

void PgConnection::fail(const std::string& why) const { throw HistoryUnavailable(shown_, 0, 0, "history: " + why); }

PGresult* PgConnection::answer() const {
  const auto deadline = std::chrono::steady_clock::now() + kAnswerTimeout;
  while (PQisBusy(conn_)) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      broken_ = true;
      fail("the server did not answer within " + std::to_string(kAnswerTimeout.count()) + " s");
    }
    pollfd p{PQsocket(conn_), POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) < 0 && errno != EINTR) {
      broken_ = true;
      fail("waiting for the server: " + std::string(std::strerror(errno)));
    }
    if (!PQconsumeInput(conn_)) {
      broken_ = true;
      fail(one_line(PQerrorMessage(conn_)));
    }
  }
  const auto failed = [](const PGresult* r) {
    return PQresultStatus(r) != PGRES_COMMAND_OK && PQresultStatus(r) != PGRES_TUPLES_OK;
  };
  PGresult* last = nullptr;  // the last result, or the first error
  while (PGresult* r = PQgetResult(conn_)) {
    if (last && failed(last)) {
      PQclear(r);
      continue;
    }
    PQclear(last);
    last = r;
  }
  if (PQstatus(conn_) == CONNECTION_BAD) broken_ = true;
  return last;
}

std::string PgConnection::why(const PGresult* r) const {
  // The server's own words (primary message, detail, hint), not the statement it quotes.
  std::string s;
  for (const int field : {PG_DIAG_MESSAGE_PRIMARY, PG_DIAG_MESSAGE_DETAIL, PG_DIAG_MESSAGE_HINT})
    if (const char* f = r ? PQresultErrorField(r, field) : nullptr; f && *f) s += (s.empty() ? "" : "; ") + one_line(f);
  if (s.empty()) s = one_line(PQerrorMessage(conn_));
  return s.empty() ? "the server gave no reason" : s;
}

PgResult PgConnection::exec(const std::string& sql, const Params& params) const {
  if (broken_) fail("the connection was lost");
  std::vector<const char*> p;
  for (const auto& v : params) {
    if (v && v->find('\0') != std::string::npos) fail("PostgreSQL text cannot hold a NUL byte");
    p.push_back(v ? v->c_str() : nullptr);
  }
  if (!PQsendQueryParams(conn_, sql.c_str(), static_cast<int>(p.size()), nullptr, p.data(), nullptr, nullptr, 0)) {
    broken_ = true;
    fail(one_line(PQerrorMessage(conn_)));
  }
  PgResult r(answer());
  const ExecStatusType st = PQresultStatus(r.raw());
  if (st != PGRES_COMMAND_OK && st != PGRES_TUPLES_OK) fail(why(r.raw()));
  return r;
}

void PgConnection::run(const char* sql, std::string* sqlstate) const {
  if (broken_) fail("the connection was lost");
  if (!PQsendQuery(conn_, sql)) {
    broken_ = true;
    fail(one_line(PQerrorMessage(conn_)));
  }
  PgResult r(answer());
  if (PQresultStatus(r.raw()) != PGRES_COMMAND_OK) {
    if (sqlstate)
      if (const char* code = PQresultErrorField(r.raw(), PG_DIAG_SQLSTATE)) *sqlstate = code;
    fail(why(r.raw()));
  }
}

void PgConnection::rollback() const noexcept {
  if (broken_ || !PQsendQuery(conn_, "ROLLBACK")) return;
  try {
    PQclear(answer());
  } catch (...) {
  }
}

void PgConnection::unlock(const std::string& advisory_key) const noexcept {
  if (broken_ || !PQsendQuery(conn_, ("SELECT pg_advisory_unlock(" + advisory_key + ")").c_str())) return;
  try {
    PQclear(answer());
  } catch (...) {
  }
}

}  // namespace inswb::session::detail
