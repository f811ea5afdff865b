// The cost model (scheduler/cost_model.h): the prior's prediction worked out
// by hand, the budgets that cap it, and learning from a seeded store (a real
// SQLite file with results stored through Store::complete); the ETA's speed
// from running jobs' reports before any job finished (scheduler/plan.h).
#include <cmath>
#include <tuple>

#include <catch2/catch.hpp>

#include "common/stopping_rule.h"
#include "scheduler/cost_model.h"
#include "scheduler/plan.h"
#include "test_store_fixture.h"
#include "common/student_t.h"

using namespace rheo;
using rheo::test::TempDir;

namespace {

JobSpec job_at(double phi, double rate, int n) {
  JobSpec j;
  j.phi = phi;
  j.rate = rate;
  j.n = n;
  return j;
}

// A finished job's result: sigma with the given relative error and n_eff,
// measured from steady_strain to strain, at a reported speed.
std::string seeded_result(const nlohmann::json& spec, double strain, double steady_strain, double rel_error,
                          double n_eff, double speed) {
  Result r;
  r.status = Status::budget_exhausted;
  r.job = job_from_json(spec);
  r.strain = strain;
  r.steady_state_strain = steady_strain;
  r.steps = static_cast<std::int64_t>(std::llround(strain / (r.job.rate * r.job.numerics.dt)));
  r.particle_steps_per_s = speed;
  r.wall_s = static_cast<double>(r.steps) * r.job.n / speed + 0.5;  // 0.5 s of overhead
  r.observables["sigma"] = {3.0e-3, rel_error * 3.0e-3, n_eff};
  r.provenance = current_provenance();
  return result_to_json(r).dump();
}

}  // namespace

TEST_CASE("cost model: the prior's prediction, by hand", "[cost]") {
  const cost::Model m;
  const cost::Prior& pr = m.prior();
  // phi 0.80, rate 1e-3, N 1000: K = k_ref exactly (every factor is 1).
  const JobSpec j = job_at(0.80, 1e-3, 1000);
  const cost::Prediction p = m.predict(j);
  CHECK(p.error_strain == Approx(pr.k_ref));
  CHECK(p.correlation_strain == Approx(pr.correlation_strain));
  CHECK(p.transient_strain == Approx(j.run.strain_transient_min + pr.transient_extra));
  // 2 % needs K / 0.02^2 = 10 strain units of plain stderr; batches are
  // 8 tau_int = 4 c = 0.8 of strain, 12 of them fit, so the Student-t
  // half-width costs t_11(0.8413)^2 more (t_11 = 1.0475 by the Cornish-Fisher
  // series 1 + 1/(2 nu) + 1/(4 nu^2) at z = 1); the floor, 10 batches = 8
  // strain units, is below; the rule's check spacing adds 5 %.
  const double q11 = student_t_quantile(0.5 * (1.0 + stopping::kErrorConfidence), 11.0);
  CHECK(q11 == Approx(1.0475).epsilon(3e-4));
  CHECK(p.measure_strain == Approx(10.0 * q11 * q11 * 1.05));
  CHECK(p.ends_by == "target");
  CHECK(p.strain == Approx(1.25 + p.measure_strain));
  CHECK(p.steps == Approx(std::ceil(p.strain / (1e-3 * 0.05))));
  CHECK(p.particle_steps == Approx(p.steps * 1000));
  // Seconds: the particle-steps and the samples (one per 0.01 strain, each
  // worth q(1000) = 240 + 1.5 x 1000 particle-steps) at the prior's speed.
  const double samples = p.steps * 1e-3 * 0.05 / 0.01;
  CHECK(p.seconds == Approx((p.particle_steps + samples * 1740.0) / pr.particle_steps_per_s + pr.overhead_s));

  // 1 % needs 40 strain units: 100 batches would fit, 32 are used
  // (t_31 = 1.0164); the target ends it.
  JobSpec tight = j;
  tight.run.rel_error = 0.01;
  const cost::Prediction t = m.predict(tight);
  CHECK(t.ends_by == "target");
  const double q31 = student_t_quantile(0.5 * (1.0 + stopping::kErrorConfidence), 31.0);
  CHECK(t.measure_strain == Approx(pr.k_ref / 1e-4 * q31 * q31 * 1.05));

  // 10 % needs 0.4 strain units, less than the floor of 10 batches (8): the
  // floor ends it (the old floor, n_eff >= 100, cost 20).
  JobSpec loose = j;
  loose.run.rel_error = 0.10;
  const cost::Prediction l = m.predict(loose);
  CHECK(l.ends_by == "floor");
  CHECK(l.measure_strain == Approx(10 * 4.0 * pr.correlation_strain * 1.05));

  // Rate 1e-5 is (1e-2)^-0.25 = 3.16x harder per strain, at 100x the steps.
  const cost::Prediction slow = m.predict(job_at(0.80, 1e-5, 1000));
  CHECK(slow.error_strain == Approx(pr.k_ref * std::pow(1e-2, -pr.rate_exponent)));
  // phi 0.78 (just above jamming): 3x the error strain.
  CHECK(m.predict(job_at(0.78, 1e-3, 1000)).error_strain == Approx(3.0 * pr.k_ref));
  // 4x the particles: half the error strain (K ~ N^-1/2).
  CHECK(m.predict(job_at(0.80, 1e-3, 4000)).error_strain == Approx(0.5 * pr.k_ref));
}

TEST_CASE("cost model: the budgets cap the prediction and say so", "[cost]") {
  const cost::Model m;
  JobSpec j = job_at(0.80, 1e-3, 1000);
  j.run.strain_max = 5.0;
  cost::Prediction p = m.predict(j);
  CHECK(p.ends_by == "strain_max");
  CHECK(p.strain == Approx(5.0));
  CHECK(p.steps == Approx(1e5));
  j.run.steps_max = 20000;
  p = m.predict(j);
  CHECK(p.ends_by == "steps_max");
  CHECK(p.steps == Approx(20000));
  CHECK(p.strain == Approx(20000 * 1e-3 * 0.05));
  j.run.particle_steps_max = 1000 * 15000 + 999;  // floor(/ n): 15000 steps
  p = m.predict(j);
  CHECK(p.ends_by == "particle_steps_max");
  CHECK(p.steps == Approx(15000));
  JobSpec quiet = job_at(0.80, 1e-3, 1000);
  quiet.observables.clear();
  p = m.predict(quiet);
  CHECK(p.ends_by == "integrate_only");
  CHECK(p.strain == Approx(quiet.run.strain_max));
}

TEST_CASE("cost model: learns error strain, correlation strain and speed from a seeded store", "[cost]") {
  TempDir dir;
  Store store(dir.file("cost.db"));
  const cost::Model prior_only(store.cost_observations());
  CHECK(prior_only.observations() == 0);

  // Three finished jobs at (0.80, 1e-3, N 100), seeds 1-3: measured 20
  // strain units (1 to 21) at 2.5 % with n_eff 50: K = 20 x 0.025^2 =
  // 0.0125, c = 20 / 50 = 0.4, at 1.0e7 particle-steps/s.
  const double k_obs = 20.0 * 0.025 * 0.025, c_obs = 20.0 / 50.0;
  std::vector<double> k_pred;
  for (int seed = 1; seed <= 3; ++seed) {
    const nlohmann::json spec = {{"phi", 0.80}, {"rate", 1e-3}, {"n", 100}, {"seed", seed}};
    store.submit("seeded", std::vector<nlohmann::json>{spec});
    const auto lease = store.lease_next("w", 60.0);
    REQUIRE(lease);
    REQUIRE(store.complete(lease->job_id, lease->attempt, seeded_result(spec, 21.0, 1.0, 0.025, 50.0, 1.0e7)));
    const cost::Model m(store.cost_observations());
    REQUIRE(m.observations() == static_cast<std::size_t>(seed));
    k_pred.push_back(m.error_strain(0.80, 1e-3, 100, 1.0));
  }
  const cost::Model m(store.cost_observations());
  const double k_prior = m.prior_error_strain(0.80, 1e-3, 100);
  // Each observation at the job's own point weighs 1, the prior 0.5 (that
  // at the global correction, the mean log-ratio shrunk by one pseudo
  // observation): after n of them the log-ratio learned is
  // (0.5 n / (n + 1) + n) / (n + 0.5) of the observed one.
  for (int n = 1; n <= 3; ++n) {
    const double f = (0.5 * n / (n + 1.0) + n) / (n + 0.5);
    CHECK(k_pred[n - 1] == Approx(k_prior * std::pow(k_obs / k_prior, f)).epsilon(1e-9));
  }
  // It learns as results come in: each prediction is closer to what was observed.
  CHECK(std::fabs(std::log(k_pred[2] / k_obs)) < std::fabs(std::log(k_pred[1] / k_obs)));
  CHECK(std::fabs(std::log(k_pred[1] / k_obs)) < std::fabs(std::log(k_pred[0] / k_obs)));
  const double f3 = (0.5 * 3 / 4.0 + 3) / 3.5;
  CHECK(m.correlation_strain(0.80, 1e-3, 100, 1.0) ==
        Approx(m.prior().correlation_strain * std::pow(c_obs / m.prior().correlation_strain, f3)).epsilon(1e-9));
  // Three equal reports cannot separate the cost of a step from that of a
  // sample: with the prior's sample cost (v = u), the loop time 4.2e7
  // particle-steps / 1e7 per s = 4.2 s is u (4.2e7 + 2100 samples x
  // q(100) = 390).
  CHECK(m.particle_steps_per_s() == Approx(1.0e7 * (4.2e7 + 2100 * 390.0) / 4.2e7).epsilon(1e-9));
  CHECK(m.overhead_s() == Approx(0.5).margin(1e-6));
  CHECK(m.speed_observations() == 3);

  // Far from the observations (phi 0.70, rate 1e-6) only the global
  // correction applies: 3/4 of the observed log-ratio, at prior weight.
  const double far = m.error_strain(0.70, 1e-6, 100, 1.0) / m.prior_error_strain(0.70, 1e-6, 100);
  CHECK(far == Approx(std::pow(k_obs / k_prior, 0.75)).epsilon(1e-3));

  // A job that blew up is not learned from.
  const nlohmann::json bad = {{"phi", 0.80}, {"rate", 1e-3}, {"n", 100}, {"seed", 9}};
  store.submit("seeded", std::vector<nlohmann::json>{bad});
  const auto lease = store.lease_next("w", 60.0);
  REQUIRE(lease);
  REQUIRE(store.complete(lease->job_id, lease->attempt, test::result_for(bad, 2e-4, Status::unstable)));
  CHECK(store.cost_observations().size() == 3);
}

TEST_CASE("cost model: friction is a coordinate, so a frictionless job does not set a frictional one's cost",
          "[cost]") {
  TempDir dir;
  Store store(dir.file("cost.db"));
  // Two finished jobs at the same (0.79, 1e-5, N 2500), as the paper sweep
  // has them (docs/paper/data): frictionless, 1.41 % from 2.6 steady strain
  // units (K = 2.6 x 0.0141^2); mu = 1, in the thickening regime, 21.5 %
  // from 2.9 (K = 2.9 x 0.215^2), 260x more.
  const double k0 = 2.6 * 0.0141 * 0.0141, k1 = 2.9 * 0.215 * 0.215;
  const nlohmann::json dry = {{"phi", 0.79}, {"rate", 1e-5}, {"n", 2500}, {"model", {{"mu", 0.0}}}};
  const nlohmann::json rough = {{"phi", 0.79}, {"rate", 1e-5}, {"n", 2500}, {"model", {{"mu", 1.0}}}};
  for (const auto& [spec, strain, err] : {std::tuple{dry, 3.6, 0.0141}, std::tuple{rough, 3.9, 0.215}}) {
    store.submit("paper", std::vector<nlohmann::json>{spec});
    const auto lease = store.lease_next("w", 60.0);
    REQUIRE(lease);
    REQUIRE(store.complete(lease->job_id, lease->attempt, seeded_result(spec, strain, 1.0, err, 20.0, 5e7)));
  }
  const std::vector<cost::Observation> obs = store.cost_observations();
  REQUIRE(obs.size() == 2);
  CHECK(obs[0].mu == 0.0);
  CHECK(obs[1].mu == 1.0);
  const cost::Model m(obs);
  const double prior = m.prior_error_strain(0.79, 1e-5, 2500);
  const double r0 = std::log(k0 / prior), r1 = std::log(k1 / prior);
  // Each job's own point weighs 1, the other's exp(-(1/2)(0.5 / 0.1)^2) (mu
  // / (1 + mu) is 0 and 1/2), the prior 0.5 at the global correction (the
  // mean log-ratio shrunk by one pseudo observation).
  const double w = std::exp(-0.5 * 25.0), global = (r0 + r1) / 3.0;
  const double learned1 = (0.5 * global + r1 + w * r0) / (1.5 + w);
  const double learned0 = (0.5 * global + r0 + w * r1) / (1.5 + w);
  CHECK(m.error_strain(0.79, 1e-5, 2500, 1.0) == Approx(prior * std::exp(learned1)).epsilon(1e-9));
  CHECK(m.error_strain(0.79, 1e-5, 2500, 0.0) == Approx(prior * std::exp(learned0)).epsilon(1e-9));
  // So the frictional job is predicted about 40x dearer than the
  // frictionless one ((k1 / k0)^(2/3): each keeps a third of the prior's
  // pull); without friction in the kernel both would get the same K.
  const double ratio = m.error_strain(0.79, 1e-5, 2500, 1.0) / m.error_strain(0.79, 1e-5, 2500, 0.0);
  CHECK(ratio > 30.0);
  CHECK(ratio < k1 / k0);
  // And through predict(): the job spec's mu picks its neighbours.
  JobSpec j = job_at(0.79, 1e-5, 2500);
  j.run.strain_max = 1e4;
  j.model.mu = 1.0;
  const double rough_strain = m.predict(j).measure_strain;
  j.model.mu = 0.0;
  CHECK(rough_strain > 10.0 * m.predict(j).measure_strain);
}

TEST_CASE("cost model: the cost of a step and of a sample, separated by two sampling densities", "[cost]") {
  // Seconds per particle-step u0 = 1 / 2e7, per sample v0 q(N) with v0 = 3 u0
  // (a machine where sampling is dear). At N 100, strain 10, dt 0.05: rate
  // 1e-2 is 2e6 particle-steps and 1000 samples, rate 1e-4 2e8 and 1000.
  const double u0 = 1.0 / 2e7, v0 = 3.0 * u0, q = 240.0 + 1.5 * 100;
  std::vector<cost::Observation> obs;
  for (double rate : {1e-2, 1e-4}) {
    cost::Observation o;
    o.phi = 0.80;
    o.rate = rate;
    o.n = 100;
    o.dt = 0.05;
    o.strain = 10.0;
    o.steady_strain = 1.0;
    o.transient_min = 1.0;
    o.rel_error = 0.03;
    o.n_eff = 50.0;
    o.steps = 10.0 / (rate * 0.05);
    const double loop = u0 * o.steps * 100 + v0 * 1000 * q;
    o.particle_steps_per_s = o.steps * 100 / loop;
    o.wall_s = loop + 0.3;
    obs.push_back(o);
  }
  const cost::Model m(obs);
  CHECK(m.particle_steps_per_s() == Approx(2e7).epsilon(1e-9));
  JobSpec j = job_at(0.80, 1e-2, 100);
  CHECK(m.run_seconds(j, 2e4) == Approx(u0 * 2e6 + v0 * 1000 * q).epsilon(1e-9));
  CHECK(m.overhead_s() == Approx(0.3).margin(1e-9));
  j.observables.clear();  // integrate only: no samples
  CHECK(m.run_seconds(j, 2e4) == Approx(u0 * 2e6).epsilon(1e-9));
}

TEST_CASE("cost model: a running job's own error refines its measure strain", "[cost]") {
  const cost::Model m;
  JobSpec j = job_at(0.80, 1e-3, 1000);
  j.run.rel_error = 0.01;
  const cost::Prediction fresh = m.predict(j);
  // 10 strain units measured at 2 % (K = 0.004, the prior's own value): no change.
  const cost::Prediction same = m.predict_running(j, fresh.transient_strain + 10.0, 0.02);
  CHECK(same.measure_strain == Approx(fresh.measure_strain));
  // At 4 % instead (K 4x the prior), worth 10 / 0.2 / 10 = 5 model weights:
  // K = 0.004 x 4^(5/6).
  const cost::Prediction worse = m.predict_running(j, fresh.transient_strain + 10.0, 0.04);
  CHECK(worse.error_strain == Approx(0.004 * std::pow(4.0, 5.0 / 6.0)));
  CHECK(worse.strain > fresh.strain);
}

TEST_CASE("ETA: a running job goes at the speed its worker reports, and so do the rest before any job finished",
          "[cost]") {
  TempDir dir;
  Store store(dir.file("eta.db"));
  std::vector<nlohmann::json> specs;
  for (int seed = 1; seed <= 2; ++seed) specs.push_back({{"phi", 0.80}, {"rate", 1e-3}, {"n", 100}, {"seed", seed}});
  store.submit("s", specs);
  const auto lease = store.lease_next("w", 60.0);
  REQUIRE(lease);
  const nlohmann::json& leased = specs[lease->spec.at("seed").get<int>() - 1];
  const nlohmann::json& other = specs[2 - lease->spec.at("seed").get<int>()];
  JobProgress p{"measuring", 2.0, 50.0, -1.0, 40000, 0.0};

  // No speed reported yet: the prior's.
  REQUIRE(store.renew(lease->job_id, lease->attempt, p, 60.0));
  const auto prior = predict_eta(store, std::string("s"), 1);
  REQUIRE(prior);
  CHECK(prior->speed_from == SpeedSource::prior);
  CHECK(prior->particle_steps_per_s == Approx(cost::Prior{}.particle_steps_per_s));

  CHECK(prior->own_speed_jobs == 0);

  // The worker reports 9e7 particle-steps/s (three times the prior: two
  // threads of a fast core, say): the same work left, the running job's at
  // that speed (a wall-clock speed, sampling included), the queued one's by
  // the model with that speed as its prior. On one worker the makespan is
  // the sum of the two.
  p.particle_steps_per_s = 9.0e7;
  REQUIRE(store.renew(lease->job_id, lease->attempt, p, 60.0));
  const auto live = predict_eta(store, std::string("s"), 1);
  REQUIRE(live);
  CHECK(live->speed_from == SpeedSource::running_jobs);
  CHECK(live->particle_steps_per_s == Approx(9.0e7));
  CHECK(live->own_speed_jobs == 1);
  CHECK(live->particle_steps_left == Approx(prior->particle_steps_left));
  cost::Prior fast;
  fast.particle_steps_per_s = 9.0e7;
  const cost::Prediction queued = cost::Model({}, fast).predict(job_from_json(other));
  const double running_left = live->particle_steps_left - queued.particle_steps;
  CHECK(running_left > 0.0);
  CHECK(live->seconds == Approx(running_left / 9.0e7 + queued.seconds).epsilon(1e-9));

  // A report that is not a speed is refused and changes nothing stored.
  for (const double bad : {-1.0, std::nan("")}) {
    JobProgress q = p;
    q.particle_steps_per_s = bad;
    CHECK_FALSE(store.renew(lease->job_id, lease->attempt, q, 60.0));
  }
  CHECK(predict_eta(store, std::string("s"), 1)->particle_steps_per_s == Approx(9.0e7));

  // Once a job finished with its speed (1e7), the model's fit to finished
  // jobs takes over.
  REQUIRE(store.complete(lease->job_id, lease->attempt, seeded_result(leased, 21.0, 1.0, 0.025, 50.0, 1.0e7)));
  const auto learned = predict_eta(store, std::string("s"), 1);
  REQUIRE(learned);
  CHECK(learned->speed_from == SpeedSource::finished_jobs);
  CHECK(learned->particle_steps_per_s == Approx(cost::Model(store.cost_observations()).particle_steps_per_s()));
  CHECK(learned->particle_steps_per_s < 2.0e7);

  // The other job runs now, and its worker reports 5e7: what is left of it
  // goes at that speed, whatever the finished job reported.
  const auto second = store.lease_next("w", 60.0);
  REQUIRE(second);
  JobProgress q{"measuring", 2.0, 50.0, -1.0, 40000, 5.0e7};
  REQUIRE(store.renew(second->job_id, second->attempt, q, 60.0));
  const auto own = predict_eta(store, std::string("s"), 1);
  REQUIRE(own);
  CHECK(own->own_speed_jobs == 1);
  CHECK(own->seconds == Approx(own->particle_steps_left / 5.0e7).epsilon(1e-9));
}
