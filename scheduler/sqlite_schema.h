#pragma once
// The SQLite schema of the store and its migrations, one place (docs/store.md).
// PRAGMA user_version holds the schema version; migrations()[k] takes a file
// from version k to k + 1 inside one transaction, so a file is always at a
// whole version. A new file runs them all.

#include <string>
#include <vector>

namespace rheo {

class Db;

constexpr int kSchemaVersion = 7;

struct Migration {
  int to_version;
  const char* what;  // one line for the event log
  const char* sql;
};

const std::vector<Migration>& migrations();

// Brings the file to `target` (default: current). Throws StoreError for a file
// from a newer rheosweep (user_version > kSchemaVersion).
void migrate(Db& db, int target = kSchemaVersion);

// The headline observables kept as result columns (NAME and NAME_err), in
// column order; each appears from the schema version that added it.
const std::vector<std::string>& headline_observables();

}  // namespace rheo
