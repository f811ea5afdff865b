// Queue orders and the list scheduler (scheduler/schedule.h), the plan
// (scheduler/plan.h), and the broker's longest-first pick on a real store
// (scheduler/lease_order.h), with and without warm-start chains.
#include <algorithm>
#include <cmath>

#include <catch2/catch.hpp>

#include "scheduler/lease_order.h"
#include "scheduler/plan.h"
#include "scheduler/schedule.h"
#include "test_store_fixture.h"

using namespace rheo;
using schedule::Order;
using schedule::Task;
using rheo::test::TempDir;

namespace {

Task task(const std::string& id, double phi, double rate, double seconds) {
  Task t;
  t.job_id = id;
  t.phi = phi;
  t.rate = rate;
  t.seconds = seconds;
  return t;
}

// One phi, four rates; cost ~ 1/rate, as a real flow curve.
std::vector<Task> one_curve() {
  return {task("a", 0.8, 1e-2, 1), task("b", 0.8, 1e-3, 10), task("c", 0.8, 1e-4, 100), task("d", 0.8, 1e-5, 1000)};
}

}  // namespace

TEST_CASE("schedule: rate order is the queue index's, lpt is longest first after one early point per phi",
          "[schedule]") {
  std::vector<Task> t = one_curve();
  t.push_back(task("e", 0.78, 1e-2, 2));
  t.push_back(task("f", 0.78, 1e-5, 3000));
  // rate: 1e-2 (phi 0.78 then 0.8), then 1e-3, 1e-4, 1e-5 (0.78 before 0.8).
  CHECK(schedule::queue_order(t, Order::rate) == std::vector<std::size_t>{4, 0, 1, 2, 5, 3});
  // lpt: the top of each phi first (0.78's 1e-2, then 0.8's), then by length.
  CHECK(schedule::queue_order(t, Order::lpt) == std::vector<std::size_t>{4, 0, 5, 3, 2, 1});
  // A phi already started owes no early point.
  CHECK(schedule::queue_order(t, Order::lpt, {0.78, 0.8}) == std::vector<std::size_t>{5, 3, 2, 1, 4, 0});
}

TEST_CASE("schedule: list scheduling, by hand, and lpt shortens the makespan", "[schedule]") {
  // Two workers, jobs 1, 10, 100, 1000 s and 2, 3000 s (two phi).
  std::vector<Task> t = one_curve();
  t.push_back(task("e", 0.78, 1e-2, 2));
  t.push_back(task("f", 0.78, 1e-5, 3000));
  // rate order 4,0,1,2,5,3: w0 e(0-2), w1 a(0-1), w1 b(1-11), w0 c(2-102),
  // w1 f(11-3011), w0 d(102-1102): makespan 3011.
  const auto rate = schedule::list_schedule(t, schedule::queue_order(t, Order::rate), 2);
  CHECK(rate.makespan == Approx(3011));
  // lpt 4,0,5,3,2,1: w0 e(0-2), w1 a(0-1), w1 f(1-3001), w0 d(2-1002),
  // w0 c(1002-1102), w0 b(1102-1112): makespan 3001.
  const auto lpt = schedule::list_schedule(t, schedule::queue_order(t, Order::lpt), 2);
  CHECK(lpt.makespan == Approx(3001));
  CHECK(lpt.start[5] == Approx(1));
  CHECK(lpt.worker[5] == 1);
  // One worker: the sum, whatever the order.
  CHECK(schedule::list_schedule(t, schedule::queue_order(t, Order::lpt), 1).makespan == Approx(4113));
}

TEST_CASE("schedule: warm-start chains run from high to low rate, lpt counts a chain with what waits on it",
          "[schedule]") {
  std::vector<Task> t = one_curve();            // chain at phi 0.8
  t.push_back(task("x", 0.78, 1e-5, 1500));     // a cold job, longer than any one job of the chain
  std::vector<JobSpec> jobs(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    jobs[k].phi = t[k].phi;
    jobs[k].rate = t[k].rate;
  }
  schedule::link_chains(t, jobs, {true, true, true, true, false});
  CHECK_FALSE(t[0].after);
  CHECK(*t[1].after == 0);
  CHECK(*t[2].after == 1);
  CHECK(*t[3].after == 2);
  CHECK_FALSE(t[4].after);
  const auto prio = schedule::chain_priority(t);
  CHECK(prio[0] == Approx(1111));  // the whole chain waits on its top
  CHECK(prio[3] == Approx(1000));
  CHECK(prio[4] == Approx(1500));
  const auto order = schedule::queue_order(t, Order::lpt);
  const auto s = schedule::list_schedule(t, order, 2);
  for (std::size_t k = 1; k < 4; ++k) CHECK(s.start[k] >= s.finish[*t[k].after] - 1e-9);
  // Both start at 0 (each is its phi's early point); the chain ends at 1111.
  CHECK(s.makespan == Approx(1500));
  CHECK(s.finish[3] == Approx(1111));
}

TEST_CASE("plan: running jobs count what is left, on the workers they hold", "[schedule]") {
  const cost::Model model;
  PlanItem a;
  a.job_id = "a";
  a.job.phi = 0.8;
  a.job.rate = 1e-3;
  a.job.n = 1000;
  PlanItem b = a;
  b.job_id = "b";
  const Plan fresh = make_plan(model, {a}, 1, Order::lpt);
  b.running = true;
  b.steps_done = static_cast<std::int64_t>(fresh.items[0].predicted.steps / 2);
  const Plan half = make_plan(model, {b}, 1, Order::lpt);
  CHECK(half.particle_steps == Approx(fresh.items[0].predicted.particle_steps - b.steps_done * 1000.0));
  CHECK(half.schedule.makespan ==
        Approx(model.run_seconds(b.job, half.particle_steps / 1000.0)));
  const Plan both = make_plan(model, {a, b}, 2, Order::lpt);
  CHECK(both.schedule.makespan == Approx(fresh.schedule.makespan));
  CHECK(both.cpu_s == Approx(fresh.cpu_s + half.cpu_s));
}

TEST_CASE("lease order: the store hands out longest first, each phi's top rate first, chains held", "[schedule]") {
  TempDir dir;
  for (bool warm : {false, true}) {
    Store store(dir.file(warm ? "warm.db" : "cold.db"));
    std::vector<nlohmann::json> specs;
    for (double phi : {0.78, 0.80})
      for (double rate : {1e-2, 1e-3, 1e-4}) specs.push_back({{"phi", phi}, {"rate", rate}, {"n", 64}});
    store.submit("grid", specs, warm);
    const QueuePick pick = lpt_pick(store);
    // Warm: only the top of each chain is free (as the broker's hold says).
    const HoldBack hold = [&](const QueuedJob& q) {
      if (!q.warm_start) return false;
      const JobSpec j = job_from_json(q.spec);
      for (const PhiJob& p : store.jobs_above(j.phi, j.rate))
        if (p.state == JobState::queued || p.state == JobState::running) return true;
      return false;
    };
    std::vector<std::pair<double, double>> got;
    for (int k = 0; k < 6; ++k) {
      const auto l = store.lease_next("w", 60.0, hold, pick);
      REQUIRE(l);
      got.emplace_back(l->spec["phi"].get<double>(), l->spec["rate"].get<double>());
      if (warm) REQUIRE(store.complete(l->job_id, l->attempt, test::result_for(l->spec)));
    }
    CHECK_FALSE(store.lease_next("w", 60.0, hold, pick));
    // The early points: each phi's 1e-2, lower phi first.
    CHECK(got[0] == std::make_pair(0.78, 1e-2));
    CHECK(got[1] == std::make_pair(0.80, 1e-2));
    if (!warm) {
      // Then longest first: 1e-4 (both at the default strain budget, so
      // tied and in the rate order), then 1e-3 (phi 0.78 needs more strain).
      CHECK(got[2] == std::make_pair(0.78, 1e-4));
      CHECK(got[3] == std::make_pair(0.80, 1e-4));
      CHECK(got[4] == std::make_pair(0.78, 1e-3));
      CHECK(got[5] == std::make_pair(0.80, 1e-3));
    } else {
      // Chains: the longer chain (phi 0.78: 1e-3 with the 1e-4 that waits on
      // it) first; at each phi 1e-3 before 1e-4.
      CHECK(got[2] == std::make_pair(0.78, 1e-3));
      const auto at = [&](double phi, double rate) {
        return std::find(got.begin(), got.end(), std::make_pair(phi, rate)) - got.begin();
      };
      CHECK(at(0.80, 1e-3) < at(0.80, 1e-4));
      CHECK(at(0.78, 1e-3) < at(0.78, 1e-4));
    }
  }
}

TEST_CASE("lease order: in a long queue the pick sees both ends, and still finds the longest job", "[schedule]") {
  TempDir dir;
  Store store(dir.file("long.db"));
  // 600 rates at one phi, 1e-2 down to 1e-5: more than the 256 rows read
  // from each end of the queue.
  std::vector<nlohmann::json> specs;
  for (int k = 0; k < 600; ++k)
    specs.push_back({{"phi", 0.80}, {"rate", 1e-2 * std::pow(1e-3, k / 599.0)}, {"n", 64}});
  store.submit("long", specs);
  const QueuePick pick = lpt_pick(store);
  std::vector<std::size_t> offered;
  const QueuePick spy = [&](const std::vector<QueuedJob>& c) {
    offered.push_back(c.size());
    return pick(c);
  };
  const auto first = store.lease_next("w", 60.0, {}, spy);
  const auto second = store.lease_next("w", 60.0, {}, spy);
  REQUIRE(first);
  REQUIRE(second);
  CHECK(offered == std::vector<std::size_t>{512, 512});
  CHECK(first->spec["rate"].get<double>() == Approx(1e-2));   // the early point of phi 0.80
  CHECK(second->spec["rate"].get<double>() == Approx(1e-5));  // the longest job, from the far end
}
