#pragma once
// A thin RAII wrapper over the SQLite C API: a connection (WAL, busy timeout,
// foreign keys on), a prepared statement with typed bind/column calls, and a
// transaction that rolls back unless committed. Errors throw StoreError with
// SQLite's message and the statement's first words.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/blob.h"
#include "scheduler/store_error.h"

struct sqlite3;
struct sqlite3_stmt;

namespace rheo {

class Statement;

class Db {
 public:
  // Opens or creates `path`; sets journal_mode=WAL, synchronous=NORMAL (WAL
  // keeps commits atomic and durable against process crashes), busy_timeout
  // and foreign_keys=ON. read_only: opens an existing file for reading only
  // (no journal-mode change, nothing created).
  explicit Db(const std::string& path, int busy_timeout_ms = 5000, bool read_only = false);
  ~Db();
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;

  void exec(const std::string& sql);  // one or more statements, no results
  Statement prepare(const std::string& sql) const;
  std::int64_t changes() const;
  int user_version() const;
  void set_user_version(int v);
  sqlite3* handle() const { return db_; }

 private:
  sqlite3* db_ = nullptr;
};

class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql);
  ~Statement();
  Statement(Statement&& o) noexcept;
  Statement& operator=(Statement&&) = delete;
  Statement(const Statement&) = delete;

  // Parameters are 1-based, as in SQLite. Each returns *this for chaining.
  Statement& bind(int i, std::int64_t v);
  Statement& bind(int i, int v) { return bind(i, static_cast<std::int64_t>(v)); }
  Statement& bind(int i, double v);
  Statement& bind(int i, const std::string& v);
  Statement& bind(int i, const char* v) { return bind(i, std::string(v)); }
  Statement& bind(int i, const Blob& v);
  Statement& bind_null(int i);
  template <class T>
  Statement& bind(int i, const std::optional<T>& v) {
    return v ? bind(i, *v) : bind_null(i);
  }

  // True while a row is available; false when done. Throws on error.
  bool step();
  // Steps a statement that returns no rows.
  void run();
  void reset();  // rebinding afterwards is allowed; bindings are cleared

  bool is_null(int col) const;  // columns are 0-based, as in SQLite
  std::int64_t int64(int col) const;
  double real(int col) const;
  std::string text(int col) const;
  Blob blob(int col) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  std::string sql_head_;
};

// A transaction that rolls back unless committed. The two kinds differ only
// in how they begin.
class TransactionScope {
 public:
  ~TransactionScope();  // rolls back unless committed
  void commit();
  TransactionScope(const TransactionScope&) = delete;
  TransactionScope& operator=(const TransactionScope&) = delete;

 protected:
  TransactionScope(Db& db, const char* begin);

 private:
  Db& db_;
  bool done_ = false;
};

// BEGIN IMMEDIATE takes the write lock at the start, so two writers never
// deadlock half-way; the busy timeout queues them instead.
class Transaction : public TransactionScope {
 public:
  explicit Transaction(Db& db) : TransactionScope(db, "BEGIN IMMEDIATE") {}
};

// A read transaction (deferred BEGIN): the reads inside see one snapshot of
// the file (WAL) and take no write lock, so writers on other connections go
// on meanwhile.
class ReadTransaction : public TransactionScope {
 public:
  explicit ReadTransaction(Db& db) : TransactionScope(db, "BEGIN") {}
};

}  // namespace rheo
