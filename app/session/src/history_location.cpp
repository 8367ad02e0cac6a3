// Where `--db` points (history_store.hpp): a SQLite file, or a PostgreSQL server through libpq. A
// connection string may hold a password, so what is shown of it is rebuilt from libpq's own parse
// of it, from the keys that name the place only.
#include <libpq-fe.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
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

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A URL whose password holds a raw '@' or '/' is split by libpq inside the password: part of it
// would be read, and shown, as the host or the database. Refused before libpq sees it.
void check_url_password(const std::string& url, const std::string& from) {
  // libpq's authority runs to the first '/': one '@' in it at most, and none in the path (the
  // database) after it; the query (?application_name=me@lab) is libpq's to read.
  const std::size_t start = url.find("://") + 3, slash = url.find('/', start);
  const std::string authority = url.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
  const std::string path = slash == std::string::npos ? "" : url.substr(slash, url.find_first_of("?#", slash) - slash);
  if (path.find('@') != std::string::npos || std::count(authority.begin(), authority.end(), '@') > 1)
    throw InputError(from +
                     ": an '@' or '/' in its user or password must be percent-encoded (%40, %2F); as it is, libpq "
                     "would read part of it as the host or the database (and show it)");
}

// postgresql://user@host:port/dbname from libpq's parse, with libpq's defaults (PGHOST, PGPORT,
// PGUSER, PGDATABASE, port 5432, the database named after the user) where the string is silent:
// the password, sslpassword and every other key stay out; the key leaves out the user too and
// writes the host in lower case, so that two spellings of one database are one key. libpq's parse
// error is not shown either: it quotes the string it could not read.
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
  const char* service_env = std::getenv("PGSERVICE");
  if (!v.count("service") && service_env && *service_env) v["service"] = service_env;
  // A service file fills what the string leaves unset: libpq's other defaults would name another
  // place, so the place is then what the string says, with the service's name.
  if (!v.count("service")) {
    const std::unique_ptr<PQconninfoOption, decltype(&PQconninfoFree)> defaults(PQconndefaults(), &PQconninfoFree);
    for (const PQconninfoOption* o = defaults.get(); o && o->keyword; ++o)
      if (o->val && *o->val && !v.count(o->keyword)) v[o->keyword] = o->val;
    if (!v.count("dbname") && v.count("user")) v["dbname"] = v["user"];
  }
  for (const char* key : {"host", "hostaddr", "port"})
    if (v.count(key) && v[key].find('@') != std::string::npos)
      throw InputError(from + ": its " + key +
                       " holds an '@': a password's '@' or '/' must be percent-encoded (%40, %2F)");
  if (v.count("port") && v["port"].find_first_not_of("0123456789,") != std::string::npos)
    throw InputError(from + ": its port is not a number (a password's '/' or ':' must be percent-encoded: %2F, %3A)");
  const std::string host = v.count("host") ? v["host"] : v.count("hostaddr") ? v["hostaddr"] : "";
  const std::string dbname = v.count("dbname") ? v["dbname"] : "";
  // Host names are case-blind; a socket folder's path is not.
  std::string place =
      (host.rfind('/', 0) == 0 ? host : lower(host)) + (v.count("port") ? ":" + v["port"] : "") + "/" + dbname;
  if (v.count("service")) place += "?service=" + v["service"];
  const std::string shown_place = host + (v.count("port") ? ":" + v["port"] : "") + "/" + dbname +
                                  (v.count("service") ? "?service=" + v["service"] : "");
  return {"postgresql://" + (v.count("user") ? v["user"] + "@" : "") + shown_place, "postgresql://" + place};
}

}  // namespace

HistoryLocation history_location(const std::string& given) {
  const std::string db = given.empty() ? default_history_path().string() : given;
  const std::string from = given.empty() ? "$INSWB_HISTORY_DB" : "--db";
  const std::size_t first = db.find_first_not_of(" \t\r\n"), last = db.find_last_not_of(" \t\r\n");
  const std::string trimmed = first == std::string::npos ? "" : db.substr(first, last - first + 1);
  const std::string scheme = url_scheme(trimmed), lowered = lower(trimmed);
  const bool pg_url = trimmed.rfind("postgresql://", 0) == 0 || trimmed.rfind("postgres://", 0) == 0;
  // What a user meant for a PostgreSQL URL but libpq would not read as one (a capital, one slash,
  // a space before it) is refused: taken for a file, it would be a SQLite file named after it.
  if (!pg_url && (lowered.rfind("postgresql:", 0) == 0 || lowered.rfind("postgres:", 0) == 0))
    throw InputError(from + " " + trimmed.substr(0, trimmed.find(':')) +
                     ":…: not a PostgreSQL URL libpq reads (postgresql://… or postgres://…, in lower case)");
  if ((pg_url || !scheme.empty()) && trimmed != db)
    throw InputError(from + " " + scheme + "://…: has spaces around it: give the URL alone");
  HistoryLocation at;
  if (pg_url || (scheme.empty() && is_keyword_string(db))) {
    const std::string what = from + (scheme.empty() ? " (a key=value string)" : " " + scheme + "://…");
    if (pg_url) check_url_password(db, what);
    at.kind = HistoryLocation::Kind::kPostgres;
    at.conninfo = db;
    const ServerNames names = server_names(db, what);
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
