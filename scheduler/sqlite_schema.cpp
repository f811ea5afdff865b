#include "scheduler/sqlite_schema.h"

#include "scheduler/sqlite_db.h"

namespace rheo {

const std::vector<Migration>& migrations() {
  static const std::vector<Migration> steps = {
      {1, "sweeps, jobs, sweep links, checkpoints, results, events", R"SQL(
CREATE TABLE sweeps (
  id      INTEGER PRIMARY KEY AUTOINCREMENT,   -- creation order = queue priority
  name    TEXT NOT NULL UNIQUE,
  created REAL NOT NULL
);
CREATE TABLE jobs (
  id             TEXT PRIMARY KEY,             -- sha256 of the canonical spec (job_identity.h)
  sweep_id       INTEGER NOT NULL REFERENCES sweeps(id),  -- first sweep that submitted it
  phi            REAL NOT NULL,
  rate           REAL NOT NULL,
  spec           TEXT NOT NULL,                -- full job JSON, defaults filled in
  state          TEXT NOT NULL DEFAULT 'queued'
                 CHECK (state IN ('queued','running','done','failed','cancelled')),
  attempt        INTEGER NOT NULL DEFAULT 0,   -- lease epoch, +1 on every lease
  worker         TEXT,
  lease_deadline REAL,
  strain         REAL NOT NULL DEFAULT 0,      -- progress, as last reported
  strain_target  REAL NOT NULL DEFAULT 0,
  phase          TEXT NOT NULL DEFAULT '',
  rel_error      REAL,
  steps          INTEGER NOT NULL DEFAULT 0,
  reason         TEXT NOT NULL DEFAULT '',
  created        REAL NOT NULL,
  updated        REAL NOT NULL
);
-- The queue, in lease order for state = 'queued': older sweeps first, then
-- higher rates, lower phi. The same index answers counts by state.
CREATE INDEX jobs_queue ON jobs (state, sweep_id, rate DESC, phi, id);
-- Counts by state of one sweep's own jobs, without visiting the rows.
CREATE INDEX jobs_by_sweep ON jobs (sweep_id, state);
CREATE INDEX jobs_running ON jobs (lease_deadline) WHERE state = 'running';
-- Which sweeps a job belongs to. linked = 1 when the job was first submitted
-- by another sweep (jobs.sweep_id != sweep_id): status of a sweep counts its
-- own jobs from jobs_by_sweep and only the linked ones by a join.
CREATE TABLE sweep_jobs (
  sweep_id INTEGER NOT NULL REFERENCES sweeps(id),
  job_id   TEXT NOT NULL REFERENCES jobs(id),
  linked   INTEGER NOT NULL DEFAULT 0,
  PRIMARY KEY (sweep_id, job_id)
) WITHOUT ROWID;
CREATE INDEX sweep_jobs_by_job ON sweep_jobs (job_id);
CREATE TABLE checkpoints (                     -- the latest one per job
  job_id  TEXT PRIMARY KEY REFERENCES jobs(id),
  attempt INTEGER NOT NULL,
  strain  REAL NOT NULL,
  blob    BLOB NOT NULL,
  stored  REAL NOT NULL
);
CREATE TABLE results (                         -- the latest one per job
  job_id     TEXT PRIMARY KEY REFERENCES jobs(id),
  attempt    INTEGER NOT NULL,
  json       TEXT NOT NULL,
  status     TEXT NOT NULL,
  strain     REAL NOT NULL,
  steps      INTEGER NOT NULL,
  wall_s     REAL NOT NULL,
  target_met INTEGER NOT NULL,
  sigma REAL, sigma_err REAL,
  p     REAL, p_err     REAL,
  eta   REAL, eta_err   REAL,
  mu_m  REAL, mu_m_err  REAL,
  z     REAL, z_err     REAL,
  stored     REAL NOT NULL
);
CREATE INDEX results_stored ON results (stored);
CREATE TABLE events (
  seq    INTEGER PRIMARY KEY AUTOINCREMENT,
  time   REAL NOT NULL,
  job_id TEXT,
  kind   TEXT NOT NULL,
  text   TEXT NOT NULL
);
)SQL"},
      {2, "dissipation and contact headline columns on results", R"SQL(
ALTER TABLE results ADD COLUMN z_nr REAL;
ALTER TABLE results ADD COLUMN z_nr_err REAL;
ALTER TABLE results ADD COLUMN sliding_fraction REAL;
ALTER TABLE results ADD COLUMN sliding_fraction_err REAL;
ALTER TABLE results ADD COLUMN gamma_total REAL;
ALTER TABLE results ADD COLUMN gamma_total_err REAL;
ALTER TABLE results ADD COLUMN gamma_fric REAL;
ALTER TABLE results ADD COLUMN gamma_fric_err REAL;
ALTER TABLE results ADD COLUMN closure REAL;
ALTER TABLE results ADD COLUMN closure_err REAL;
ALTER TABLE results ADD COLUMN delta_v REAL;
ALTER TABLE results ADD COLUMN delta_v_err REAL;
-- Backfill from the stored JSON, so old results answer the new columns too.
UPDATE results SET
  z_nr = json_extract(json, '$.observables.z_nr.mean'),
  z_nr_err = json_extract(json, '$.observables.z_nr.stderr'),
  sliding_fraction = json_extract(json, '$.observables.sliding_fraction.mean'),
  sliding_fraction_err = json_extract(json, '$.observables.sliding_fraction.stderr'),
  gamma_total = json_extract(json, '$.observables.gamma_total.mean'),
  gamma_total_err = json_extract(json, '$.observables.gamma_total.stderr'),
  gamma_fric = json_extract(json, '$.observables.gamma_fric.mean'),
  gamma_fric_err = json_extract(json, '$.observables.gamma_fric.stderr'),
  closure = json_extract(json, '$.observables.closure.mean'),
  closure_err = json_extract(json, '$.observables.closure.stderr'),
  delta_v = json_extract(json, '$.observables.delta_v.mean'),
  delta_v_err = json_extract(json, '$.observables.delta_v.stderr');
)SQL"},
      {3, "index of events by job", R"SQL(
-- A job's history (Store::job_events) without scanning the whole log.
CREATE INDEX events_by_job ON events (job_id, seq);
)SQL"},
      {4, "warm start as a property of the sweep; index of jobs by phi and rate", R"SQL(
-- 1: the sweep's jobs are warm-started (scheduler/warm_start.h): a job waits
-- while a higher-rate job of its chain is queued or running, then starts from
-- that chain's nearest finished state. Any command that runs the broker
-- (serve, run) reads it here, so the sweep behaves the same under each.
ALTER TABLE sweeps ADD COLUMN warm_start INTEGER NOT NULL DEFAULT 0 CHECK (warm_start IN (0, 1));
-- A job's chain (same phi, higher rate) without scanning the table.
CREATE INDEX jobs_by_phi ON jobs (phi, rate);
)SQL"},
      {5, "lease bindings: who may act on a lease", R"SQL(
-- One row per job, for its latest lease (docs/protocol.md, "Who may act on a
-- lease"): the attempt it was written for, the random lease token handed
-- out with the job, the CURVE key of the connection that took it ('' in
-- plain text), and the spec exactly as sent (canonical JSON, defaults
-- filled in, after any retry or warm-start change), which a result's echo
-- and a checkpoint's identity are checked against.
CREATE TABLE leases (
  job_id   TEXT PRIMARY KEY REFERENCES jobs(id),
  attempt  INTEGER NOT NULL,
  token    TEXT NOT NULL,
  peer_key TEXT NOT NULL,
  spec     TEXT NOT NULL
);
)SQL"},
      {6, "warm starts and retries as data: final states, warm-start sources, retry decisions", R"SQL(
-- The final configuration of a finished job, as its worker sent it with the
-- result (docs/protocol.md, `result.final_state`): extended XYZ text
-- (worker/io/xyz.h), kept as bytes the scheduler never parses, so a warm
-- start hands it to a worker on any host. One row per job, the latest.
CREATE TABLE final_states (
  job_id  TEXT PRIMARY KEY REFERENCES jobs(id),
  attempt INTEGER NOT NULL,
  xyz     BLOB NOT NULL,
  stored  REAL NOT NULL
);
-- A warm-started job's start, fixed at its first lease (docs/store.md, "Warm
-- start"): the source job and a copy of the source's final state as it was
-- then, sent again with every lease that has no checkpoint, so the start
-- never changes. legacy_path: a start an older scheduler chose, written as
-- an XYZ file and named in the spec's init.from_file ("from ID via PATH"
-- events); those jobs go on with that file (their checkpoints name it).
CREATE TABLE warm_starts (
  job_id      TEXT PRIMARY KEY REFERENCES jobs(id),
  source_id   TEXT NOT NULL,
  xyz         BLOB,
  legacy_path TEXT,
  chosen      REAL NOT NULL,
  CHECK (xyz IS NOT NULL OR legacy_path IS NOT NULL)
);
INSERT INTO warm_starts (job_id, source_id, legacy_path, chosen)
  SELECT e.job_id, substr(e.text, 6, instr(e.text, ' via ') - 6), substr(e.text, instr(e.text, ' via ') + 5), e.time
  FROM events e
  WHERE e.kind = 'warm-start' AND e.job_id IS NOT NULL AND e.text LIKE 'from % via %'
    AND instr(e.text, ' via ') > 6
    AND e.seq = (SELECT max(seq) FROM events l WHERE l.job_id = e.job_id AND l.kind = 'warm-start'
                 AND l.text LIKE 'from % via %' AND instr(l.text, ' via ') > 6);
-- The dt-halved retry (scheduler/lease_policy.h): the attempt that blew up
-- (NULL: never retried) and what the result's notes.retry says. Filled for
-- older files from their first "retry-halve-dt" event, "unstable at attempt
-- N (...); retried once ...".
ALTER TABLE jobs ADD COLUMN retry_attempt INTEGER;
ALTER TABLE jobs ADD COLUMN retry_text TEXT;
UPDATE jobs SET
  retry_text = (SELECT e.text FROM events e WHERE e.job_id = jobs.id AND e.kind = 'retry-halve-dt'
                ORDER BY e.seq LIMIT 1),
  retry_attempt = (SELECT CAST(substr(e.text, 21) AS INTEGER) FROM events e
                   WHERE e.job_id = jobs.id AND e.kind = 'retry-halve-dt' ORDER BY e.seq LIMIT 1)
  WHERE EXISTS (SELECT 1 FROM events e WHERE e.job_id = jobs.id AND e.kind = 'retry-halve-dt');
)SQL"},
      {7, "a running job's speed, as its worker last reported it", R"SQL(
-- progress.particle_steps_per_s of the latest heartbeat or checkpoint
-- (0: none yet). The ETA's speed until a finished job has reported one
-- (scheduler/plan.h, predict_eta), so a worker's threads count from its
-- first heartbeat instead of from its first result.
ALTER TABLE jobs ADD COLUMN particle_steps_per_s REAL NOT NULL DEFAULT 0;
)SQL"},
  };
  return steps;
}

const std::vector<std::string>& headline_observables() {
  static const std::vector<std::string> names = {"sigma", "p",    "eta",         "mu_m",       "z",
                                                 "z_nr",  "sliding_fraction", "gamma_total", "gamma_fric",
                                                 "closure", "delta_v"};
  return names;
}

void migrate(Db& db, int target) {
  const int have = db.user_version();
  if (have > kSchemaVersion)
    throw StoreError("database schema version " + std::to_string(have) + " is newer than this rheosweep (" +
                     std::to_string(kSchemaVersion) + "): use a newer binary");
  for (const Migration& m : migrations()) {
    if (m.to_version <= have || m.to_version > target) continue;
    Transaction tx(db);
    // Re-read under the write lock: another process may have migrated first.
    if (db.user_version() >= m.to_version) continue;
    db.exec(m.sql);
    db.set_user_version(m.to_version);
    tx.commit();
  }
}

}  // namespace rheo
