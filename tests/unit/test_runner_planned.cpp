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
std::size_t expected_end(const ScalarSeries& series, const JobSpec& job) {
  const std::vector<double> sigma = series.sigma();
  std::size_t first = 0;  // the samples before strain_transient_min
  while (first < series.size() && series.strain[first] < job.run.strain_transient_min - 1e-9) ++first;
  for (std::size_t n = stopping::kFirstCheck; n <= sigma.size(); ++n) {
    if (!stopping::is_check_point(n) || n < first + 2 * analysis::kMinBlocks) continue;
    const analysis::MserResult cut = analysis::mser_truncation(sigma.data(), n, first);
    if (cut.at_limit) continue;
    const analysis::TBatchMeansResult b = analysis::batch_means_t(sigma.data() + cut.start, n - cut.start);
    if (!b.enough || b.mean == 0.0) continue;
    if (stopping::target_met(b, job.run.rel_error)) return 0;
    return cut.start + stopping::planned_steady_samples(n - cut.start, b.stderr_ / std::fabs(b.mean),
                                                        job.run.rel_error, std::size_t{1} << 62);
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
  CHECK(r.notes.at("planned_end") == "sample " + std::to_string(end) + " (strain " +
                                          [&] {
                                            char b[32];
                                            std::snprintf(b, sizeof b, "%.6g", c.series.strain[end - 1]);
                                            return std::string(b);
                                          }() +
                                          ")");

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
  for (const double share : {0.05, 0.5, 0.95}) {
    const int k = static_cast<int>(share * static_cast<double>(polls));
    INFO("interrupted at poll " << k << " of " << polls);
    Result first;
    const Blob cp = test::interrupted_at(job, k, nullptr, &first);
    REQUIRE(first.reason == "interrupted");
    const Planned resumed = run_planned(job, &cp);
    CHECK(test::comparable(resumed.result) == test::comparable(whole.result));
  }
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
