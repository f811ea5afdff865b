// The SQLite wrapper (scheduler/sqlite_db.h): a transaction that is not
// committed leaves nothing behind; BEGIN IMMEDIATE takes the write lock at
// once, so a second writer waits for the busy timeout and then fails cleanly
// instead of half-writing; blobs round-trip byte for byte, empty included.
#include <catch2/catch.hpp>

#include "scheduler/sqlite_db.h"
#include "test_store_fixture.h"

using namespace rheo;
using rheo::test::TempDir;

namespace {
std::int64_t count(const Db& db) {
  auto q = db.prepare("SELECT count(*) FROM t");
  q.step();
  return q.int64(0);
}
}  // namespace

TEST_CASE("an uncommitted transaction rolls back, a committed one stays", "[store][sqlite]") {
  TempDir dir;
  Db db(dir.file("t.db"));
  db.exec("CREATE TABLE t (x INTEGER)");
  {
    Transaction tx(db);
    db.prepare("INSERT INTO t VALUES (1)").run();
    // no commit: as if an exception had left the scope
  }
  CHECK(count(db) == 0);
  {
    Transaction tx(db);
    db.prepare("INSERT INTO t VALUES (1)").run();
    tx.commit();
  }
  CHECK(count(db) == 1);
  Db other(dir.file("t.db"));
  CHECK(count(other) == 1);  // visible to another connection once committed
}

TEST_CASE("a second writer waits for the busy timeout, then fails with a reason", "[store][sqlite]") {
  TempDir dir;
  Db a(dir.file("t.db"));
  a.exec("CREATE TABLE t (x INTEGER)");
  Db b(dir.file("t.db"), /*busy_timeout_ms=*/50);
  Transaction holds(a);
  a.prepare("INSERT INTO t VALUES (1)").run();
  CHECK_THROWS_WITH(Transaction(b), Catch::Contains("database is locked"));
  CHECK(count(b) == 0);  // readers still see the last commit (WAL)
  holds.commit();
  CHECK(count(b) == 1);
}

TEST_CASE("blobs and text round-trip exactly", "[store][sqlite]") {
  TempDir dir;
  Db db(dir.file("t.db"));
  db.exec("CREATE TABLE b (k INTEGER, v BLOB NOT NULL, s TEXT)");
  const Blob bytes = {0, 255, 1, 0, 128};
  db.prepare("INSERT INTO b VALUES (1, ?, ?)").bind(1, bytes).bind(2, std::string("a\0b", 3)).run();
  db.prepare("INSERT INTO b VALUES (2, ?, NULL)").bind(1, Blob{}).run();
  auto q = db.prepare("SELECT v, s FROM b ORDER BY k");
  REQUIRE(q.step());
  CHECK(q.blob(0) == bytes);
  CHECK(q.text(1) == std::string("a\0b", 3));
  REQUIRE(q.step());
  CHECK(q.blob(0).empty());
  CHECK_FALSE(q.is_null(0));  // an empty blob is not NULL
  CHECK(q.is_null(1));
  CHECK_FALSE(q.step());
  CHECK_THROWS_WITH(db.prepare("SELECT nope FROM b"), Catch::Contains("no such column: nope"));
}
