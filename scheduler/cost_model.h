#pragma once
// The cost model (docs/performance.md "Cost model"): what a job will cost
// before it runs, in strain, steps, particle-steps and seconds of one worker,
// learned from the finished jobs of the store. Pure functions of the job spec
// and the observations: no SQLite, no clock (the store query that feeds it is
// Store::cost_observations, scheduler/cost_store.cpp).
//
// A job runs its transient, then measures until the error of mean sigma
// (batch means, a Student-t half-width: common/stopping_rule.h) reaches
// run.rel_error with at least 10 batches of 8 tau_int each, or a budget ends
// it first. The model predicts:
//   transient strain  T = run.strain_transient_min + the MSER cut past it
//   error strain      K = measured strain x (relative stderr)^2, the strain
//                         of measurement a relative error of 1 needs; an
//                         error e needs K / e^2 (stderr ~ 1/sqrt(strain))
//   correlation strain c = measured strain / n_eff of sigma (= 2 tau_int as a
//                         strain); a batch is b = 8 tau_int = 4 c of strain
//   measure strain    M = 1.05 max(t_{B-1}(q)^2 K / rel_error^2, 10 b):
//                         B = the batches that fit in K / rel_error^2,
//                         clamped to [10, 32], q = (1 + 0.6827) / 2; the
//                         floor 10 b = 40 c; 1.05 the mean overshoot of a
//                         rule looked at every 10 % growth of the series
//   strain            min(T + M, strain_max), steps = strain / (rate dt),
//                     capped by steps_max and particle_steps_max / n;
//                     particle-steps = n x steps
//   seconds           u x particle-steps + v x samples x q(N) + overhead:
//                     u the seconds per particle-step, v those per sample
//                     in units of q(N) = 240 + 1.5 N particle-steps (what a
//                     sample costs: measure() ~ N, the stopping rule's
//                     blocking ~ constant), overhead per job (preparation,
//                     start). At N = 16 and rate 1e-2 a sample every 10
//                     steps costs more than the steps; at low rates nothing.
// Each of K, c and T - strain_transient_min is a built-in prior (Prior, from
// docs/accuracy.md) times a learned correction: the log-ratio observed /
// prior of every finished job, averaged with a Gaussian kernel in (phi,
// log10 rate, log2 N, mu / (1 + mu)) around the job, shrunk to the mean
// correction of all observations when few are near, and that mean to 1 when
// there are few. Friction is a coordinate because it changes the physics
// the cost follows: at phi 0.79 and rate 1e-5 (N 2500) a frictionless job
// reached 1.41 % from 2.6 steady strain units where one with mu = 1, in the
// thickening regime, had 21.5 % from 2.9 (K 0.00052 against 0.134).
// u and v are a least-squares fit to the loop times of the finished jobs
// (steps x N / the particle-steps per second each reported), weighted by
// relative error; with too little spread in samples per step to separate
// them, v = u (the prior's sample cost); overhead is the median of wall time
// less loop time.

#include <cstddef>
#include <string>
#include <vector>

#include "common/job_spec.h"

namespace rheo::cost {

// One finished job (converged, planned_length or budget_exhausted) as the model learns from it.
struct Observation {
  double phi = 0.0, rate = 0.0;
  int n = 0;
  double mu = 1.0;                  // its job's model.mu (the job default)
  double dt = 0.0;
  double strain = 0.0;              // total strain integrated
  double steady_strain = 0.0;       // where the steady part starts (MSER cut)
  double transient_min = 0.0;       // its job's run.strain_transient_min
  double rel_error = 0.0;           // relative stderr of sigma reached
  double sample_strain = 0.01;      // its job's run.sample_strain
  double n_eff = 0.0;               // of sigma
  double particle_steps_per_s = 0;  // as its worker reported (0: unknown)
  double wall_s = 0.0;
  double steps = 0.0;
  std::string host;                 // provenance.host of the worker
};

// The built-in prior, for a store that knows nothing yet. From the runs of
// docs/accuracy.md (phi 0.78 and 0.80; rates 1e-2, 1e-3, 1e-4; N 100 to 2500):
// a single run's relative error of sigma after strain S is sqrt(K / S) with
//   K = k_ref (rate / 1e-3)^-rate_exponent (N / 1000)^-n_exponent
//       x phi_factor^((0.80 - phi) / 0.02), the phi term clamped to [1/3, 9]
// (0.004 at phi 0.80, rate 1e-3, N 1000: 2.1 % after strain 9; 0.0074 at
// rate 1e-4; ~3x larger at phi 0.78, just above jamming, and growing there at
// low rate); the stress decorrelates over a strain of 0.1 - 0.35.
struct Prior {
  double k_ref = 0.004;
  double rate_exponent = 0.25;
  double n_exponent = 0.5;
  double phi_factor = 3.0;
  double correlation_strain = 0.2;
  double transient_extra = 0.25;       // MSER cut past strain_transient_min
  double particle_steps_per_s = 3.0e7; // one core (docs/performance.md): 1 / u
  double sample_cost_base = 240.0;     // q(N) = base + per_particle N, in particle-steps
  double sample_cost_per_particle = 1.5;
  double overhead_s = 0.2;             // per job: preparation, process start
};

// What a job is predicted to cost.
struct Prediction {
  double error_strain = 0.0;        // K
  double correlation_strain = 0.0;  // c
  double transient_strain = 0.0;    // T
  double measure_strain = 0.0;      // M, before the budgets
  double strain = 0.0;              // total, within the budgets
  double steps = 0.0;
  double particle_steps = 0.0;
  double seconds = 0.0;             // on one worker of the learned speed
  // What ends it, by the model: "target", "floor" (the batch floor),
  // "strain_max", "steps_max", "particle_steps_max", or "integrate_only"
  // (no observables: the strain budget).
  std::string ends_by;
};

// The median of v (0 when empty): the model's overhead per job, and the
// ETA's speed from the running jobs' reports (scheduler/plan.cpp).
double median(std::vector<double> v);

class Model {
 public:
  explicit Model(std::vector<Observation> observations = {}, Prior prior = {});

  Prediction predict(const JobSpec& job) const;
  // The same with a part already done (a running job): `strain_done` and its
  // current relative error (< 0 unknown) refine the measure strain; the
  // prediction is for the whole job.
  Prediction predict_running(const JobSpec& job, double strain_done, double rel_error) const;

  double error_strain(double phi, double rate, int n, double mu) const;
  double correlation_strain(double phi, double rate, int n, double mu) const;
  double transient_extra(double phi, double rate, int n, double mu) const;
  // Particle-steps per second of one worker, sampling aside (1 / u): learned
  // from the speeds workers reported (results' particle_steps_per_s).
  double particle_steps_per_s() const { return 1.0 / u_; }
  // Seconds of one worker for `steps` of `job` (sampling included, the
  // per-job overhead not).
  double run_seconds(const JobSpec& job, double steps) const;
  double overhead_s() const;

  const Prior& prior() const { return prior_; }
  std::size_t observations() const { return obs_.size(); }
  // Observations that carried a speed (particle_steps_per_s > 0).
  std::size_t speed_observations() const { return n_speed_; }

  // The prior values alone.
  double prior_error_strain(double phi, double rate, int n) const;

 private:
  struct Point {
    double phi, lrate, ln, friction;  // friction: mu / (1 + mu)
  };
  struct Learned {
    std::vector<Point> at;
    std::vector<double> log_ratio;  // log(observed / prior) at each point
    double global = 0.0;            // shrunk mean of log_ratio
  };
  static Learned learn(std::vector<Point> at, std::vector<double> log_ratio, double shrink);
  double correction(const Learned& l, double phi, double rate, int n, double mu) const;
  Prediction finish(const JobSpec& job, Prediction p) const;

  Prior prior_;
  std::vector<Observation> obs_;
  double sample_cost(int n) const;  // q(N)
  Learned k_, c_, t_;
  double u_ = 0.0, v_ = 0.0;
  double overhead_s_ = 0.0;
  std::size_t n_speed_ = 0;
};

}  // namespace rheo::cost
