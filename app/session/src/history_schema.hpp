#pragma once
// The history's one schema for both backends (docs/history.md "Schema"): numbered migrations, each
// written once per SQL dialect, applied in one transaction from a store's version to
// kHistorySchemaVersion and recorded in its schema_version table.
#include <string>
#include <vector>

namespace inswb::session::detail {

struct Migration {
  int version;
  const char* what;      // one line, for `inswb history migrate`
  const char* sqlite;    // statements, separated by ';'
  const char* postgres;  // the same tables and columns in PostgreSQL's dialect
};

/// Versions 1 .. kHistorySchemaVersion, in order.
const std::vector<Migration>& history_migrations();

/// The refusal of a store newer than this program, naming both versions (and the inswb that
/// migrated the store, when it is known).
std::string newer_schema_reason(int store_version, const std::string& migrated_by);

}  // namespace inswb::session::detail
