// The planned stopping rule (run.stopping "planned", common/stopping_rule.h):
// the run's end is fixed once, at the first check point with enough batches,
// and the run goes to it without looking again (status planned_length,
// target_met by the final estimate). The end is recomputed here from the
// sampled series the final checkpoint holds, with the rule's check points
// walked independently of the runner. The plan survives a checkpoint (same
// bits), and a resume with another target plans again.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "common/binary_io.h"
#include "common/runner_checkpoint.h"
#include "common/stopping_rule.h"
#include "worker/run/stopping_criterion.h"
#include "runner_fixture.h"
#include "worker/analysis/steady_state.h"

using namespace rheo;

namespace {

// small_job() (N = 64, rate 1e-2, a sample every 20 steps) with a target
// that the first estimate with enough batches does not meet.
JobSpec planned_job(double rel_error = 0.03) {
  JobSpec job = test::small_job();
  job.run.rel_error = rel_error;
  job.run.strain_max = 400.0;
  job.run.stopping = RunParams::Stopping::planned;
  job.observables = {"flow"};
  return job;
}

struct Planned {
  Result result;
  Blob final_checkpoint;
};

Planned run_planned(const JobSpec& job, const Blob* resume = nullptr) {
  Planned p;
  RunHooks hooks;
  hooks.on_checkpoint = [&](const Blob& b, const Progress&) { p.final_checkpoint = b; };
  p.result = run_job(job, hooks, resume);
  return p;
}

// The end the rule fixes, walked over the check points of the stored series:
// the first check with a steady part the transient search does not put at
// its limit and enough batches; 0 when that estimate already met the target.
// `after`: only checks past this many samples (a resumed run's first look).
std::size_t expected_end(const ScalarSeries& series, const JobSpec& job, std::size_t after = 0) {
  const std::vector<double> sigma = series.sigma();
  std::size_t first = 0;  // the samples before strain_transient_min
  while (first < series.size() && series.strain[first] < job.run.strain_transient_min - 1e-9) ++first;
  for (std::size_t n = stopping::kFirstCheck; n <= sigma.size(); ++n) {
    if (n <= after || !stopping::is_check_point(n) || n < first + 2 * analysis::kMinBlocks) continue;
    const analysis::MserResult cut = analysis::mser_truncation(sigma.data(), n, first);
    if (cut.at_limit) continue;
    const analysis::TBatchMeansResult b = analysis::batch_means_t(sigma.data() + cut.start, n - cut.start);
    if (!stopping::decidable(b)) continue;
    const std::size_t steady_end = stopping::planned_first_look(b, n - cut.start, job.run.rel_error, std::size_t{1} << 62);
    return steady_end == 0 ? 0 : cut.start + steady_end;
  }
  return 0;
}

}  // namespace

TEST_CASE("the planned rule runs to the end its first estimate fixed, and says so", "[runner][stopping]") {
  const JobSpec job = planned_job();
  const Planned p = run_planned(job);
  const Result& r = p.result;
  INFO(to_string(r.status) << " at strain " << r.strain << " " << r.reason);
  REQUIRE(r.status == Status::planned_length);
  REQUIRE(r.reason.empty());
  const RunnerCheckpoint c = decode_checkpoint(job, p.final_checkpoint);
  CHECK(c.counters.plan_rel_error == job.run.rel_error);

  // The end recomputed from the series: the run stopped at exactly that sample.
  const std::size_t end = expected_end(c.series, job);
  REQUIRE(end > 0);
  CHECK(c.counters.plan_samples == static_cast<std::int64_t>(end));
  CHECK(c.series.size() == end);
  CHECK(r.steps == static_cast<std::int64_t>(end) * 20);  // a sample every 20 steps, no change of dt
  char at[32];
  std::snprintf(at, sizeof at, "%.6g", c.series.strain[end - 1]);
  CHECK(r.notes.at("planned_end") == "sample " + std::to_string(end) + " (strain " + at + ")");
  CHECK(c.series.strain[end - 1] == Approx(r.strain).epsilon(1e-12));

  // target_met is the final estimate's verdict, either way.
  const Estimate& sig = r.observables.at("sigma");
  CHECK(r.target_met == (sig.stderr_ <= job.run.rel_error * std::fabs(sig.mean)));
  CHECK_FALSE(r.notes.count("budget"));

  // The sequential rule on the same job stops elsewhere: at the first check
  // that meets the target, not at the planned sample.
  JobSpec sequential = job;
  sequential.run.stopping = RunParams::Stopping::sequential;
  const Result s = run_job(sequential);
  REQUIRE(s.status == Status::converged);
  CHECK(s.steps != r.steps);
  CHECK_FALSE(s.notes.count("planned_end"));
}

TEST_CASE("a planned run resumed from a checkpoint gives the same bits, before and after the end is fixed",
          "[runner][stopping][checkpoint]") {
  const JobSpec job = planned_job();
  const Planned whole = run_planned(job);
  REQUIRE(whole.result.status == Status::planned_length);
  const std::int64_t polls = whole.result.steps / 50;  // should_stop is polled every 50 steps
  for (const double share : {0.05, 0.75, 0.95}) {
    const int k = static_cast<int>(share * static_cast<double>(polls));
    INFO("interrupted at poll " << k << " of " << polls);
    Result first;
    const Blob cp = test::interrupted_at(job, k, nullptr, &first);
    REQUIRE(first.reason == "interrupted");
    // Early on the end is not fixed yet; at three quarters of the run it is.
    const RunnerCheckpoint c = decode_checkpoint(job, cp);
    if (share < 0.1)
      CHECK(c.counters.plan_samples == 0);
    else
      CHECK(c.counters.plan_samples == decode_checkpoint(job, whole.final_checkpoint).counters.plan_samples);
    const Planned resumed = run_planned(job, &cp);
    CHECK(test::comparable(resumed.result) == test::comparable(whole.result));
  }
}

TEST_CASE("a budget before the planned end ends the run budget_exhausted, and extended it ends as one run would",
          "[runner][stopping][checkpoint]") {
  const JobSpec job = planned_job();
  const Planned whole = run_planned(job);
  REQUIRE(whole.result.status == Status::planned_length);
  const std::int64_t end = decode_checkpoint(job, whole.final_checkpoint).counters.plan_samples;

  JobSpec short_job = job;
  short_job.run.strain_max = 0.75 * whole.result.strain;  // the end is fixed by then (the test above)
  const Planned cut = run_planned(short_job);
  REQUIRE(cut.result.status == Status::budget_exhausted);
  CHECK_FALSE(cut.result.target_met);
  char at[32];
  std::snprintf(at, sizeof at, "%.6g", decode_checkpoint(job, whole.final_checkpoint).series.strain[end - 1]);
  CHECK(cut.result.notes.at("planned_end") == "sample " + std::to_string(end) + " (strain " + at + "), not reached");

  // Extended to the whole budget: the run the whole job is, bit for bit.
  const Planned extended = run_planned(job, &cut.final_checkpoint);
  CHECK(test::comparable(extended.result) == test::comparable(whole.result));
  // And a finished planned run extended with a longer budget only is already
  // over: no step more, the same result.
  JobSpec longer = job;
  longer.run.strain_max = 800.0;
  const Planned again = run_planned(longer, &whole.final_checkpoint);
  CHECK(again.result.status == Status::planned_length);
  CHECK(again.result.steps == whole.result.steps);
  nlohmann::json a = test::comparable(again.result), w = test::comparable(whole.result);
  a.erase("job");
  w.erase("job");
  CHECK(a == w);
}

TEST_CASE("a planned job within its target at the first decidable check converges there, with no end planned",
          "[runner][stopping]") {
  JobSpec job = planned_job(0.2);
  const Planned p = run_planned(job);
  REQUIRE(p.result.status == Status::converged);
  CHECK(p.result.target_met);
  CHECK_FALSE(p.result.notes.count("planned_end"));
  CHECK(decode_checkpoint(job, p.final_checkpoint).counters.plan_samples == 0);
  // The sequential rule converges at the same check: the first one it can decide.
  job.run.stopping = RunParams::Stopping::sequential;
  CHECK(run_job(job).steps == p.result.steps);
}

TEST_CASE("planned_steady_samples: C (error / target)^2 times the samples, at least one more, at most the cap",
          "[stopping]") {
  CHECK(stopping::planned_steady_samples(100, 0.2, 0.1, 1000) == 400);
  CHECK(stopping::planned_steady_samples(100, 0.2, 0.1, 1000, 1.5) == 600);
  CHECK(stopping::planned_steady_samples(100, 0.1005, 0.1, 1000) == 102);  // ceil(100.9)
  CHECK(stopping::planned_steady_samples(100, 0.1, 0.1, 1000) == 101);     // at least one more
  CHECK(stopping::planned_steady_samples(100, 0.5, 0.1, 1000) == 1000);    // 2500, capped
  CHECK(stopping::planned_steady_samples(100, std::nan(""), 0.1, 1000) == 1000);
  CHECK(stopping::planned_steady_samples(100, 1e300, 1e-300, 1000) == 1000);
}

TEST_CASE("a planned run extended to a tighter target plans its end again", "[runner][stopping][checkpoint]") {
  const Planned loose = run_planned(planned_job(0.03));
  REQUIRE(loose.result.status == Status::planned_length);
  const JobSpec tight = planned_job(0.015);
  const Planned extended = run_planned(tight, &loose.final_checkpoint);
  INFO(to_string(extended.result.status) << " at strain " << extended.result.strain);
  REQUIRE((extended.result.status == Status::planned_length || extended.result.status == Status::converged));
  CHECK(extended.result.steps > loose.result.steps);
  const RunnerCheckpoint c = decode_checkpoint(tight, extended.final_checkpoint);
  if (extended.result.status == Status::planned_length) {
    CHECK(c.counters.plan_rel_error == 0.015);
    CHECK(c.counters.plan_samples == static_cast<std::int64_t>(c.series.size()));
    // Planned again from the series the extension saw, at its first check.
    CHECK(c.counters.plan_samples == static_cast<std::int64_t>(
                                           expected_end(c.series, tight, static_cast<std::size_t>(loose.result.steps / 20))));
  }
}

TEST_CASE("run.stopping reads sequential or planned, and only planned enters the job's identity", "[job][stopping]") {
  using nlohmann::json;
  const json base = json::parse(R"({"phi": 0.8, "rate": 1e-3, "n": 64})");
  const JobSpec plain = job_from_json(base);
  CHECK(plain.run.stopping == RunParams::Stopping::sequential);
  CHECK_FALSE(job_to_json(plain)["run"].contains("stopping"));
  json seq = base;
  seq["run"]["stopping"] = "sequential";
  CHECK(job_to_json(job_from_json(seq)) == job_to_json(plain));
  json planned = base;
  planned["run"]["stopping"] = "planned";
  const JobSpec p = job_from_json(planned);
  CHECK(p.run.stopping == RunParams::Stopping::planned);
  CHECK(job_to_json(p)["run"]["stopping"] == "planned");
  CHECK(job_from_json(job_to_json(p)).run.stopping == RunParams::Stopping::planned);
  json bad = base;
  bad["run"]["stopping"] = "fixed";
  try {
    job_from_json(bad);
    FAIL("accepted run.stopping \"fixed\"");
  } catch (const JobError& e) {
    CHECK(std::string(e.what()) == "job.run.stopping: must be \"sequential\" or \"planned\" (got \"fixed\")");
  }
}

TEST_CASE("a planned checkpoint resumed as a sequential job keeps no plan", "[runner][stopping][checkpoint]") {
  const JobSpec job = planned_job();
  const Planned whole = run_planned(job);
  const std::int64_t polls = whole.result.steps / 50;
  const Blob cp = test::interrupted_at(job, static_cast<int>(0.75 * static_cast<double>(polls)));
  REQUIRE(decode_checkpoint(job, cp).counters.plan_samples > 0);
  JobSpec sequential = job;
  sequential.run.stopping = RunParams::Stopping::sequential;
  const Planned s = run_planned(sequential, &cp);
  CHECK(s.result.status != Status::planned_length);
  CHECK_FALSE(s.result.notes.count("planned_end"));
  CHECK(decode_checkpoint(sequential, s.final_checkpoint).counters.plan_samples == 0);
  BlobReader r(s.final_checkpoint);
  r.get<std::uint64_t>();
  CHECK(r.get<std::uint32_t>() == 2u);  // no plan: written in the format older binaries read
}

TEST_CASE("once the end is planned, the progress says when it comes: at that sample's step", "[runner][stopping]") {
  const JobSpec job = planned_job();
  const Planned whole = run_planned(job);
  const std::int64_t end_step = decode_checkpoint(job, whole.final_checkpoint).counters.plan_samples * 20;
  // Progress at every poll (every 50 steps): the last reports before the
  // end all name the planned end's step.
  std::vector<std::int64_t> targets;
  RunHooks hooks;
  hooks.progress_interval_s = 0.0;
  hooks.on_progress = [&](const Progress& p) {
    if (p.phase == Phase::measuring && p.steps > 0) targets.push_back(p.target_steps);
  };
  run_job(job, hooks);
  REQUIRE(targets.size() > 10);
  for (std::size_t k = targets.size() - 10; k < targets.size(); ++k) CHECK(targets[k] == end_step);
  // The budget's last step at the planned end: the end is reached, not past the budget.
  JobSpec tight = job;
  tight.run.strain_max = static_cast<double>(end_step) * 5e-4;
  const Result r = run_job(tight);
  CHECK(r.status == Status::planned_length);
  CHECK(r.steps == end_step);
}

TEST_CASE("the rule decides only on enough batches, a nonzero mean and a finite error", "[stopping]") {
  analysis::TBatchMeansResult b;
  b.mean = 1.0;
  b.stderr_ = 0.2;
  b.enough = true;
  CHECK(stopping::decidable(b));
  CHECK(stopping::planned_first_look(b, 100, 0.1, 1000) == 400);
  CHECK(stopping::planned_first_look(b, 100, 0.25, 1000) == 0);  // within the target: converged
  b.enough = false;
  CHECK_FALSE(stopping::decidable(b));
  b.enough = true;
  for (const double bad : {std::nan(""), HUGE_VAL}) {
    b.stderr_ = bad;
    CHECK_FALSE(stopping::decidable(b));
  }
  b.stderr_ = 0.2;
  b.mean = 0.0;
  CHECK_FALSE(stopping::decidable(b));
}
