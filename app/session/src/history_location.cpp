// Where `--db` points (history_store.hpp): a SQLite file, or a PostgreSQL server through libpq. A
// connection string may hold a password, so what is shown of it is rebuilt from libpq's own parse
// of it, from the keys that name the place only.
#include <libpq-fe.h>

#include <algorithm>
#include <cctype>
#include <inswb/devices/error.hpp>
#include <inswb/session/history_store.hpp>
#include <map>
#include <memory>

namespace inswb::session {
namespace {

namespace fs = std::filesystem;

// An RFC 3986 scheme followed by "://": its scheme, else empty.
std::string url_scheme(const std::string& s) {
  const std::size_t colon = s.find("://");
  if (colon == std::string::npos || colon == 0 || !std::isalpha(static_cast<unsigned char>(s[0]))) return "";
  const bool scheme = std::all_of(s.begin(), s.begin() + static_cast<long>(colon), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.';
  });
  return scheme ? s.substr(0, colon) : "";
}

// A libpq keyword string: its first word is one of libpq's own keys followed by '=' (a file named
// "a=b.sqlite" is not one: "a" is no key).
bool is_keyword_string(const std::string& s) {
  const std::size_t start = s.find_first_not_of(" \t");
  if (start == std::string::npos) return false;
  const std::size_t eq = s.find('=', start);
  if (eq == std::string::npos) return false;
  std::string key = s.substr(start, eq - start);
  key.erase(key.find_last_not_of(" \t") + 1);
  const std::unique_ptr<PQconninfoOption, decltype(&PQconninfoFree)> defaults(PQconndefaults(), &PQconninfoFree);
  for (const PQconninfoOption* o = defaults.get(); o && o->keyword; ++o)
    if (key == o->keyword) return true;
  return false;
}

struct ServerNames {
  std::string shown, key;
};

// postgresql://user@host:port/dbname from libpq's parse: the password, sslpassword and every other
// key stay out; the key leaves out the user too. libpq's parse error is not shown either: it
// quotes the string it could not read.
ServerNames server_names(const std::string& conninfo, const std::string& from) {
  char* error = nullptr;
  const std::unique_ptr<PQconninfoOption, decltype(&PQconninfoFree)> parsed(PQconninfoParse(conninfo.c_str(), &error),
                                                                            &PQconninfoFree);
  if (!parsed) {
    PQfreemem(error);
    throw InputError(from +
                     ": not a connection URL or key=value string libpq can read (its message is not shown: it "
                     "may quote a password); see docs/history.md");
  }
  std::map<std::string, std::string> v;
  for (const PQconninfoOption* o = parsed.get(); o->keyword; ++o)
    if (o->val && *o->val) v[o->keyword] = o->val;
  const std::string host = v.count("host") ? v["host"] : v.count("hostaddr") ? v["hostaddr"] : "";
  std::string place = host;
  if (v.count("port")) place += ":" + v["port"];
  place += "/" + (v.count("dbname") ? v["dbname"] : "");
  if (v.count("service")) place += "?service=" + v["service"];
  return {"postgresql://" + (v.count("user") ? v["user"] + "@" : "") + place, "postgresql://" + place};
}

}  // namespace

HistoryLocation history_location(const std::string& given) {
  const std::string db = given.empty() ? default_history_path().string() : given;
  const std::string from = given.empty() ? "$INSWB_HISTORY_DB" : "--db";
  HistoryLocation at;
  const std::string scheme = url_scheme(db);
  if (scheme == "postgresql" || scheme == "postgres" || (scheme.empty() && is_keyword_string(db))) {
    at.kind = HistoryLocation::Kind::kPostgres;
    at.conninfo = db;
    const ServerNames names =
        server_names(db, from + (scheme.empty() ? " (a key=value string)" : " " + scheme + "://…"));
    at.shown = names.shown;
    at.key = names.key;
    return at;
  }
  if (!scheme.empty())
    throw InputError(from + " " + scheme +
                     "://…: a URL of no history inswb keeps (a SQLite file path, or a postgresql:// URL)");
  at.file = db;
  at.shown = db;
  at.key = fs::absolute(at.file).string();  // as the manifests of inswb before schema 3 keyed it
  return at;
}

std::unique_ptr<HistoryStore> open_history(const HistoryLocation& at, HistoryAccess access) {
  if (at.kind == HistoryLocation::Kind::kPostgres) return open_postgres_history(at.conninfo, at.shown, access);
  return open_sqlite_history(at.file, access);
}

bool history_may_exist(const HistoryLocation& at) {
  if (at.kind == HistoryLocation::Kind::kPostgres) return true;
  std::error_code ec;
  return fs::exists(at.file, ec);
}

}  // namespace inswb::session
