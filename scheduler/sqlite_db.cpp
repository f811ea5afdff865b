#include "scheduler/sqlite_db.h"

#include <sqlite3.h>

namespace rheo {

namespace {

[[noreturn]] void raise(sqlite3* db, const std::string& what) {
  throw StoreError("sqlite: " + what + ": " + (db ? sqlite3_errmsg(db) : "out of memory"));
}

std::string head(const std::string& sql) {
  std::string h;
  for (char c : sql) {
    if (h.size() >= 48) {
      h += "...";
      break;
    }
    h += (c == '\n' || c == '\t') ? ' ' : c;
  }
  return h;
}

}  // namespace

Db::Db(const std::string& path, int busy_timeout_ms, bool read_only) {
  const int flags =
      (read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE) | SQLITE_OPEN_NOMUTEX;
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError(path + ": cannot open database: " + msg);
  }
  sqlite3_busy_timeout(db_, busy_timeout_ms);
  sqlite3_extended_result_codes(db_, 1);
  // 32 MiB of page cache: a 100 000-job submit keeps its indexes in memory.
  // The first statement is where a file that is not a database shows itself.
  char* err = nullptr;
  const char* setup = read_only ? "PRAGMA foreign_keys=ON; PRAGMA cache_size=-32768; PRAGMA user_version;"
                                : "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL; PRAGMA foreign_keys=ON; "
                                  "PRAGMA cache_size=-32768;";
  if (sqlite3_exec(db_, setup, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError(path + ": cannot use as a database: " + msg);
  }
}

Db::~Db() { sqlite3_close_v2(db_); }

void Db::exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    throw StoreError("sqlite: " + head(sql) + ": " + msg);
  }
}

Statement Db::prepare(const std::string& sql) const { return Statement(db_, sql); }
std::int64_t Db::changes() const { return sqlite3_changes(db_); }

int Db::user_version() const {
  Statement s(db_, "PRAGMA user_version");
  s.step();
  return static_cast<int>(s.int64(0));
}

void Db::set_user_version(int v) { exec("PRAGMA user_version=" + std::to_string(v)); }

Statement::Statement(sqlite3* db, const std::string& sql) : db_(db), sql_head_(head(sql)) {
  if (sqlite3_prepare_v2(db_, sql.c_str(), static_cast<int>(sql.size()), &stmt_, nullptr) != SQLITE_OK)
    raise(db_, "prepare " + sql_head_);
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement::Statement(Statement&& o) noexcept : db_(o.db_), stmt_(o.stmt_), sql_head_(std::move(o.sql_head_)) {
  o.stmt_ = nullptr;
}

Statement& Statement::bind(int i, std::int64_t v) {
  if (sqlite3_bind_int64(stmt_, i, v) != SQLITE_OK) raise(db_, "bind " + sql_head_);
  return *this;
}
Statement& Statement::bind(int i, double v) {
  if (sqlite3_bind_double(stmt_, i, v) != SQLITE_OK) raise(db_, "bind " + sql_head_);
  return *this;
}
Statement& Statement::bind(int i, const std::string& v) {
  if (sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT) != SQLITE_OK)
    raise(db_, "bind " + sql_head_);
  return *this;
}
Statement& Statement::bind(int i, const Blob& v) {
  // An empty blob is stored as a zero-length blob, not NULL.
  static const std::uint8_t empty = 0;
  const void* p = v.empty() ? static_cast<const void*>(&empty) : static_cast<const void*>(v.data());
  if (sqlite3_bind_blob64(stmt_, i, p, v.size(), SQLITE_TRANSIENT) != SQLITE_OK) raise(db_, "bind " + sql_head_);
  return *this;
}
Statement& Statement::bind_null(int i) {
  if (sqlite3_bind_null(stmt_, i) != SQLITE_OK) raise(db_, "bind " + sql_head_);
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  raise(db_, sql_head_);
}

void Statement::run() {
  while (step()) {
  }
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

bool Statement::is_null(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
std::int64_t Statement::int64(int col) const { return sqlite3_column_int64(stmt_, col); }
double Statement::real(int col) const { return sqlite3_column_double(stmt_, col); }
std::string Statement::text(int col) const {
  const auto* p = sqlite3_column_text(stmt_, col);
  return p ? std::string(reinterpret_cast<const char*>(p), sqlite3_column_bytes(stmt_, col)) : std::string();
}
Blob Statement::blob(int col) const {
  const auto* p = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt_, col));
  const int n = sqlite3_column_bytes(stmt_, col);
  return p ? Blob(p, p + n) : Blob();
}

TransactionScope::TransactionScope(Db& db, const char* begin) : db_(db) { db_.exec(begin); }

TransactionScope::~TransactionScope() {
  if (!done_) {
    try {
      db_.exec("ROLLBACK");
    } catch (...) {
      // Nothing to do: SQLite rolls back a failed transaction itself.
    }
  }
}

void TransactionScope::commit() {
  db_.exec("COMMIT");
  done_ = true;
}

}  // namespace rheo
