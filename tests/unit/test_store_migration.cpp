// Schema versions (scheduler/sqlite_schema.h): a new file is at the current
// version in WAL mode; a file written at version 1 opens, migrates to the
// current version with its data intact and the new columns backfilled from
// the stored result JSON; a version-3 file gains the sweep's warm-start flag
// (off for its sweeps); a version-5 file gains warm-start and retry columns
// filled from its event text; a file from a newer binary is refused.
#include <catch2/catch.hpp>

#include "scheduler/job_identity.h"
#include "scheduler/sqlite_db.h"
#include "scheduler/sqlite_schema.h"
#include "scheduler/warm_start_dispatch.h"
#include "test_store_fixture.h"

#include <algorithm>
#include <tuple>

using nlohmann::json;
using namespace rheo;
using rheo::test::small_job;
using rheo::test::TempDir;

TEST_CASE("a new file is at the current schema version, in WAL mode", "[store][schema]") {
  TempDir dir;
  { Store s(dir.file("s.db")); }
  Db db(dir.file("s.db"));
  CHECK(db.user_version() == kSchemaVersion);
  auto q = db.prepare("PRAGMA journal_mode");
  REQUIRE(q.step());
  CHECK(q.text(0) == "wal");
  // The migration steps go 1, 2, ... with no gap up to the current version.
  for (std::size_t k = 0; k < migrations().size(); ++k) CHECK(migrations()[k].to_version == int(k) + 1);
  CHECK(migrations().back().to_version == kSchemaVersion);
}

TEST_CASE("a version-1 file migrates with its jobs and results intact", "[store][schema]") {
  TempDir dir;
  const std::string path = dir.file("v1.db");
  const json spec = small_job(0.78, 1e-4);
  const JobIdentity id = job_identity(spec);
  // A result as version 1 stored it: the JSON, and only the v1 columns.
  Result r;
  r.status = Status::converged;
  r.target_met = true;
  r.strain = 2.0;
  r.steps = 10;
  r.job = job_from_json(spec);
  r.observables["sigma"] = {2e-4, 4e-6, 30};
  r.observables["closure"] = {0.001, 0.002, 30};
  r.observables["gamma_fric"] = {5e-9, 1e-10, 30};
  const std::string result = result_to_json(r).dump();
  {
    Db db(path);
    migrate(db, 1);
    REQUIRE(db.user_version() == 1);
    db.exec("INSERT INTO sweeps (name, created) VALUES ('old', 1.0)");
    db.prepare("INSERT INTO jobs (id, sweep_id, phi, rate, spec, state, attempt, created, updated) "
               "VALUES (?, 1, 0.78, 1e-4, ?, 'done', 1, 1.0, 2.0)")
        .bind(1, id.id)
        .bind(2, id.full.dump())
        .run();
    db.prepare("INSERT INTO sweep_jobs (sweep_id, job_id) VALUES (1, ?)").bind(1, id.id).run();
    db.prepare("INSERT INTO results (job_id, attempt, json, status, strain, steps, wall_s, target_met, "
               "sigma, sigma_err, stored) VALUES (?, 1, ?, 'converged', 2.0, 10, 0.5, 1, 2e-4, 4e-6, 2.0)")
        .bind(1, id.id)
        .bind(2, result)
        .run();
    // The v1 results table has no closure column yet.
    CHECK_THROWS_AS(db.prepare("SELECT closure FROM results"), StoreError);
  }

  ManualClock clock(10.0);
  Store s(path, &clock);
  {
    Db db(path);
    CHECK(db.user_version() == kSchemaVersion);
  }
  const auto rows = s.results({});
  REQUIRE(rows.size() == 1);
  CHECK(rows[0].sweep == "old");
  CHECK(rows[0].state == JobState::done);
  CHECK(rows[0].observables.at("sigma").first == 2e-4);
  // Backfilled by migration 2 from the stored JSON:
  CHECK(rows[0].observables.at("closure").first == 0.001);
  CHECK(rows[0].observables.at("closure").second == 0.002);
  CHECK(rows[0].observables.at("gamma_fric").first == 5e-9);
  // The migrated store works: the same job is recognised, a new one is added.
  const SubmitCounts c = s.submit("old", {spec, small_job(0.79, 1e-4)});
  CHECK(c.existing == 1);
  CHECK(c.added == 1);
  const auto l = s.lease_next("w", 30.0);
  REQUIRE(l);
  CHECK(l->spec.at("phi") == 0.79);
}

TEST_CASE("a version-3 file migrates to 4: its sweeps are cold, and warm start is then kept per sweep",
          "[store][schema]") {
  TempDir dir;
  const std::string path = dir.file("v3.db");
  const json spec = small_job(0.78, 1e-4);
  const JobIdentity id = job_identity(spec);
  {
    Db db(path);
    migrate(db, 3);
    REQUIRE(db.user_version() == 3);
    db.exec("INSERT INTO sweeps (name, created) VALUES ('old', 1.0)");
    db.prepare("INSERT INTO jobs (id, sweep_id, phi, rate, spec, state, created, updated) "
               "VALUES (?, 1, 0.78, 1e-4, ?, 'queued', 1.0, 1.0)")
        .bind(1, id.id)
        .bind(2, id.full.dump())
        .run();
    db.prepare("INSERT INTO sweep_jobs (sweep_id, job_id) VALUES (1, ?)").bind(1, id.id).run();
    // Version 3 has no warm-start column.
    CHECK_THROWS_AS(db.prepare("SELECT warm_start FROM sweeps"), StoreError);
  }
  ManualClock clock(10.0);
  Store s(path, &clock);
  {
    Db db(path);
    CHECK(db.user_version() == kSchemaVersion);
    // The chain look-up has its index.
    auto q = db.prepare("SELECT count(*) FROM sqlite_master WHERE type = 'index' AND name = 'jobs_by_phi'");
    REQUIRE(q.step());
    CHECK(q.int64(0) == 1);
  }
  // A sweep from before warm start existed runs cold, as it did.
  CHECK_FALSE(s.warm_start("old"));
  const auto l = s.lease_next("w", 30.0);
  REQUIRE(l);
  CHECK(l->job_id == id.id);
  CHECK_FALSE(l->warm_start);
  // The new column is written by submit and kept by a later submit without it.
  s.submit("new", {small_job(0.79, 1e-4)}, /*warm_start=*/true);
  CHECK(s.warm_start("new"));
  s.submit("new", {small_job(0.80, 1e-4)});
  CHECK(s.warm_start("new"));
  s.set_warm_start("new", false);
  CHECK_FALSE(s.warm_start("new"));
  CHECK_THROWS_WITH(s.warm_start("none"), Catch::Contains("no sweep named \"none\""));
}

TEST_CASE("a version-5 file migrates to 6: warm starts and retries recorded as events become columns",
          "[store][schema]") {
  TempDir dir;
  const std::string path = dir.file("v5.db");
  const JobIdentity top = job_identity(small_job(0.80, 1e-2));
  const JobIdentity warm = job_identity(small_job(0.80, 1e-3));
  const JobIdentity retried = job_identity(small_job(0.78, 1e-2));
  const JobIdentity plain = job_identity(small_job(0.78, 1e-3));
  const std::string legacy = "/data/old.db.warm/" + warm.id + ".xyz";
  const std::string retry_text =
      "unstable at attempt 2 (overlap: max overlap 0.61 R_small at particle 17 (limit 0.5) at strain 16); retried "
      "once with dt halved from the checkpoint at strain 8";
  {
    // As a version-5 scheduler left it: a warm-started job queued again
    // after its worker was lost, a retried job, and the events that were
    // then the only record of both.
    Db db(path);
    migrate(db, 5);
    REQUIRE(db.user_version() == 5);
    db.exec("INSERT INTO sweeps (name, created, warm_start) VALUES ('ws', 1.0, 1)");
    auto job = db.prepare("INSERT INTO jobs (id, sweep_id, phi, rate, spec, state, attempt, created, updated) "
                          "VALUES (?, 1, ?, ?, ?, ?, ?, 1.0, 2.0)");
    for (const auto& [id, state, attempt] : {std::tuple{&top, "done", 1}, std::tuple{&warm, "queued", 1},
                                             std::tuple{&retried, "queued", 2}, std::tuple{&plain, "queued", 0}}) {
      job.reset();
      job.bind(1, id->id).bind(2, id->full.at("phi").get<double>()).bind(3, id->full.at("rate").get<double>());
      job.bind(4, id->full.dump()).bind(5, state).bind(6, attempt).run();
      db.prepare("INSERT INTO sweep_jobs (sweep_id, job_id) VALUES (1, ?)").bind(1, id->id).run();
    }
    auto ev = db.prepare("INSERT INTO events (time, job_id, kind, text) VALUES (?, ?, ?, ?)");
    const auto event = [&](double t, const std::string& job_id, const std::string& kind, const std::string& text) {
      ev.reset();
      ev.bind(1, t);
      if (job_id.empty()) ev.bind_null(2);
      else ev.bind(2, job_id);
      ev.bind(3, kind).bind(4, text).run();
    };
    event(1.0, "", "warm-start", "sweep ws: warm start on");  // store-wide, not a job's start
    event(2.0, warm.id, "warm-start", "from " + top.id + " via " + legacy);
    event(3.0, retried.id, "retry-halve-dt", retry_text);
    event(4.0, plain.id, "warm-start-skipped", "cold start: no checkpoint");
    CHECK_THROWS_AS(db.prepare("SELECT retry_attempt FROM jobs"), StoreError);
  }
  ManualClock clock(10.0);
  Store s(path, &clock);
  {
    Db db(path);
    CHECK(db.user_version() == kSchemaVersion);
    auto q = db.prepare("SELECT count(*) FROM jobs");
    REQUIRE(q.step());
    CHECK(q.int64(0) == 4);  // nothing lost
  }
  // The warm start, from its event: the source, and the file the older
  // scheduler wrote (the job's checkpoints name it, so it goes on with it).
  const auto w = s.warm_start_of(warm.id);
  REQUIRE(w);
  CHECK(w->source_id == top.id);
  CHECK(w->legacy_path == legacy);
  CHECK_FALSE(w->xyz);
  CHECK_FALSE(s.warm_start_of(top.id));
  CHECK_FALSE(s.warm_start_of(plain.id));
  // The retry, from its event: the attempt that blew up and the note.
  const auto r = s.retry_of(retried.id);
  REQUIRE(r);
  CHECK(r->unstable_attempt == 2);
  CHECK(r->text == retry_text);
  CHECK_FALSE(s.retry_of(warm.id));
  CHECK_FALSE(s.retry_of(plain.id));
  // The warm-started job's start is fixed: it is not held back again, and it
  // goes out with the older scheduler's file as before.
  std::vector<std::string> leased;
  while (const auto l = s.lease_next("w", 30.0, [&s](const QueuedJob& q) { return warm_start::held_back(s, q); })) {
    leased.push_back(l->job_id);
    if (l->job_id != warm.id) continue;
    const auto start = warm_start::start_for(s, *l, l->spec);
    CHECK(start.spec.at("init").at("from_file") == legacy);
    CHECK_FALSE(start.configuration);
  }
  CHECK(std::count(leased.begin(), leased.end(), warm.id) == 1);
}

TEST_CASE("migrating twice is a no-op, and a newer file is refused", "[store][schema]") {
  TempDir dir;
  const std::string path = dir.file("s.db");
  { Store s(path); }
  { Store s(path); }  // already current
  {
    Db db(path);
    db.set_user_version(kSchemaVersion + 1);
  }
  CHECK_THROWS_WITH(Store(path), Catch::Contains("newer than this rheosweep"));
}

TEST_CASE("released migration steps are never edited", "[store][schema]") {
  // Files in the wild were written by these exact steps; changing one would
  // leave those files with a schema the code does not expect. A change of
  // schema is a new step at the end (and a new line here), never an edit.
  const std::vector<std::string> released = {
      "6778d3693b9a6952557594359ed81c89f47f03adac534ca8d825251dd4966ba0",  // v1
      "90c68919147fd2f0e6b5fce1541483fa6c1caba0706076338c0e185adee0c372",  // v2
      "79c47254f222bc0a5d59f631b8f911765709483b6762867643b8c8c8f1bf7aad",  // v3
      "5a721db0fc7f441ab48ffb84bf401fcf3380b627b591b4141e01e04dbd14273c",  // v4
      "24012f16d6a4fc1e193e72dc17bb82a57b18a7b6b7a5bb99a5578ee18286d944",  // v5
      "add6fd8f095aec199ef966902c70e50e04a699c25c3e5cabae1fd9a3ff26b720",  // v6
  };
  REQUIRE(migrations().size() >= released.size());
  for (std::size_t k = 0; k < released.size(); ++k) {
    INFO("migration to version " << migrations()[k].to_version);
    CHECK(sha256_hex(migrations()[k].sql) == released[k]);
  }
}
