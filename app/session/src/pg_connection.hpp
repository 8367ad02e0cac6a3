#pragma once
// Private: one libpq connection of the PostgreSQL history (history_postgres.cpp), with a deadline
// on every answer, so that a server that stops answering fails a statement instead of hanging the
// run. Every failure is HistoryUnavailable naming the location as shown, never the conninfo.
#include <libpq-fe.h>

#include <optional>
#include <string>
#include <vector>

namespace inswb::session::detail {

using Params = std::vector<std::optional<std::string>>;  // text parameters; nullopt: NULL

class PgResult {
 public:
  explicit PgResult(PGresult* r) : r_(r) {}
  ~PgResult() { PQclear(r_); }
  PgResult(PgResult&& o) noexcept : r_(o.r_) { o.r_ = nullptr; }
  PgResult(const PgResult&) = delete;
  PgResult& operator=(const PgResult&) = delete;
  PgResult& operator=(PgResult&&) = delete;
  int rows() const { return PQntuples(r_); }
  std::string text(int row, int col) const;  // "" for NULL
  long long integer(int row, int col) const;
  double real(int row, int col) const;
  bool null(int row, int col) const { return PQgetisnull(r_, row, col) != 0; }
  PGresult* raw() const { return r_; }

 private:
  PGresult* r_;
};

class PgConnection {
 public:
  PgConnection(const std::string& conninfo, const std::string& shown);
  ~PgConnection() { PQfinish(conn_); }
  PgConnection(const PgConnection&) = delete;
  PgConnection& operator=(const PgConnection&) = delete;

  /// One statement with text parameters; its rows.
  PgResult exec(const std::string& sql, const Params& params = {}) const;
  /// Statements without parameters, several at once (the migrations); SQLSTATE of a failure in
  /// *sqlstate when given.
  void run(const char* sql, std::string* sqlstate = nullptr) const;
  /// Best effort, never throwing: nothing is sent on a connection that failed.
  void rollback() const noexcept;
  void unlock(const std::string& advisory_key) const noexcept;
  std::string user() const { return PQuser(conn_) ? PQuser(conn_) : ""; }
  const std::string& shown() const { return shown_; }

 private:
  PGresult* answer() const;  // the statement's last result, waiting at most kAnswerTimeout
  [[noreturn]] void fail(const std::string& why) const;
  std::string why(const PGresult* r) const;
  PGconn* conn_ = nullptr;
  std::string shown_;
  mutable bool broken_ = false;  // timed out or lost: its state is unknown, send nothing more
};

/// libpq's message on one line: its lines joined by " ".
std::string one_line(const std::string& s);

}  // namespace inswb::session::detail
