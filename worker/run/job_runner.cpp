// The run loop (docs/result.md "How a run ends"):
//   prepare or restore -> shear, checking health every kHealthInterval steps
//   -> every sample_strain: measure, append to the series, keep the state as
//      "last good" (at most every kGoodStateSpacing steps) -> past
//      strain_transient_min: MSER on sigma for the end of the transient,
//      batch means for the error of its mean, checked at geometrically spaced
//      sample counts (stopping_rule.h) -> stop when the target is met,
//      the budget is spent, the state blows up, or the caller asks.
// Every decision to stop depends only on the sampled series and the step
// count, never on wall time, so a job gives the same bits however often it is
// interrupted and resumed. Wall time only paces the progress and checkpoint
// hooks.
//
// Bookkeeping (runner_checkpoint.h, RunnerCounters): budgets and the
// transient are held in strain and turned into step counts for the dt being
// integrated; the series is counted in samples, equally spaced in strain. A
// resume at another dt (the dt rule) starts a new segment of the strain clock
// and changes nothing else but the steps per sample.
#include "worker/run/job_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <optional>
#include <stdexcept>

#include "common/dt_rule.h"
#include "common/stopping_rule.h"
#include "worker/run/stopping_criterion.h"
#include "worker/analysis/steady_state.h"
#include "worker/engine/simulation.h"
#include "worker/io/xyz.h"
#include "worker/run/checkpoint_pacing.h"
#include "worker/run/microstructure.h"
#include "common/runner_checkpoint.h"
#include "worker/run/series_estimates.h"

namespace rheo {

namespace {

using Clock = std::chrono::steady_clock;
using engine::Health;
using engine::Simulation;

// Health is checked this often (and at every sample). A blow-up grows by
// orders of magnitude within tens of steps, so this catches it before the
// numbers overflow, at a cost below 1 % of a step's work.
constexpr std::int64_t kHealthInterval = 50;
// The last good state (handed over on a blow-up) is kept at a sample at
// least this many steps after the previous one: saving the engine costs
// about 20 steps' work at N = 10^4, so at high rates (20 steps per sample)
// keeping every sample would double the run time; this bounds it to ~2 %.
constexpr std::int64_t kGoodStateSpacing = 1000;
// The planned rule's end at most this many samples (a budget ends a run long
// before; the cap only keeps the count in range).
constexpr std::size_t kMaxPlanSamples = std::size_t{1} << 62;
// The speed a progress report carries is measured over the loop so far, and
// reported only once that is this long: over its first steps (50 after a
// resume took 7.6 ms at N 2500, five times a later step's pace) it would
// tell a progress line or a scheduler's ETA that the job is five times
// slower than it is.
constexpr double kSpeedWindow_s = 1.0;

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Whole steps for a strain interval, at least one; saturates instead of
// overflowing for absurd budgets (strain_max 1e7 at gdot dt 1e-12).
std::int64_t steps_for(double strain, double strain_per_step) {
  const double s = std::round(strain / strain_per_step);
  if (!(s < 9.0e18)) return std::numeric_limits<std::int64_t>::max();
  return std::max<std::int64_t>(1, static_cast<std::int64_t>(s));
}

// What the stopping rule knows after a sample.
struct SteadyState {
  bool measurable = false;  // enough samples past strain_transient_min
  analysis::MserResult mser;
  analysis::TBatchMeansResult sigma;
  std::size_t steady_samples = 0;  // samples from the MSER cut on
  double rel_error = -1.0;
  std::int64_t target_steps = 0;  // Progress::target_steps
  bool target_past_budget = false;
};

// CPU seconds of the calling thread (the shearing thread), for pacing checkpoints.
double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

class Runner {
 public:
  Runner(const JobSpec& job, const RunHooks& hooks) : job_(job), hooks_(hooks), micro_(job) {
    result_.job = job;
    result_.provenance = current_provenance();
    // At gdot = 0 the shear clock gdot t would stand still: strains in the job
    // are then read as times (docs/job.md).
    gdot_ = job.rate > 0.0 ? job.rate : 1.0;
    strain_per_step_ = gdot_ * job.numerics.dt;
    sampling_ = !job.observables.empty();
  }

  Result run(const Blob* resume, const Configuration* start) {
    start_ = Clock::now();
    progress(Phase::preparing, true);
    if (!start_state(resume, start)) return finish_invalid();
    schedule();
    remember_good_state();
    loop_start_ = last_progress_ = last_checkpoint_ = Clock::now();
    loop_steps0_ = counters_.steps;

    Status status = Status::budget_exhausted;
    std::string reason;
    // A planned run resumed at its end (extended with a longer budget only)
    // is already over: the same result, no step more.
    if (sampling_ && plan_reached()) status = Status::planned_length;
    while (status != Status::planned_length) {
      if (counters_.steps >= budget_steps_) break;
      // Up to the next event: a sample, a health check, the end of the budget.
      std::int64_t until = std::min(budget_steps_, (counters_.steps / kHealthInterval + 1) * kHealthInterval);
      if (counters_.next_sample_step > counters_.steps) until = std::min(until, counters_.next_sample_step);
      if (hooks_.threads) {
        const int t = hooks_.threads();
        if (t != sim_->threads()) sim_->set_threads(t);
      }
      sim_->run(until - counters_.steps);
      counters_.steps = until;
      const bool sample_now = counters_.steps == counters_.next_sample_step;
      if (sample_now || counters_.steps % kHealthInterval == 0) {
        const Health h = sim_->health();
        if (h != Health::ok) {
          status = Status::unstable;
          // e.g. "overlap: max overlap 0.61 R_small at particle 17 (limit 0.5) at strain 3.214"
          reason = std::string(engine::to_string(h)) + ": " + sim_->health_detail();
          if (hooks_.on_checkpoint) hooks_.on_checkpoint(good_checkpoint(), good_progress_);
          break;
        }
      }
      if (sample_now) {
        take_sample();
        if (counters_.steps - good_counters_.steps >= kGoodStateSpacing) remember_good_state();
        if (sampling_ && plan_reached()) {
          status = Status::planned_length;
          break;
        }
        if (sampling_ && evaluate_now()) {
          if (closure_open()) {
            halve_dt();
          } else if (converged()) {
            status = Status::converged;
            break;
          }
        }
      }
      if (counters_.steps % kHealthInterval == 0) {
        if (hooks_.should_stop && hooks_.should_stop()) {
          reason = "interrupted";
          if (hooks_.on_checkpoint) hooks_.on_checkpoint(checkpoint_now(), current_progress());
          break;
        }
        pace_hooks();
      }
    }
    session_steps_ = counters_.steps - loop_steps0_;
    if (status != Status::unstable && reason.empty() && hooks_.on_checkpoint)
      hooks_.on_checkpoint(checkpoint_now(), current_progress());  // the final state, for extending
    if (status != Status::unstable && reason.empty() && hooks_.on_final_state)
      hooks_.on_final_state(sim_->configuration());  // the state a warm start of the chain begins from
    return finish(status, reason);
  }

 private:
  bool start_state(const Blob* resume, const Configuration* start) {
    try {
      if (resume) {
        RunnerCheckpoint c = decode_checkpoint(job_, *resume);
        counters_ = c.counters;
        series_ = std::move(c.series);
        sim_.emplace(Simulation::restore(job_, c.engine));
        BlobReader mr(c.micro);
        micro_.load(mr);
        micro_bytes_ = std::move(c.micro);
        if (counters_.dt != resume_dt()) continue_at_dt(resume_dt());
        // An end planned for another target (a job extended to a tighter
        // one) is planned again at the next check; a sequential resume
        // keeps none.
        if (!planned() || counters_.plan_rel_error != job_.run.rel_error) drop_plan();
      } else {
        if (start)
          sim_.emplace(Simulation::from_configuration(job_, *start));
        else if (!job_.init.from_file.empty())
          sim_.emplace(Simulation::from_configuration(job_, io::read_xyz_file(job_.init.from_file)));
        else
          sim_.emplace(Simulation::prepare(job_));
        counters_.dt = job_.numerics.dt;
        counters_.sample_spacing =
            static_cast<double>(steps_for(job_.run.sample_strain, strain_per_step_)) * strain_per_step_;
        counters_.next_sample_step = steps_for(counters_.sample_spacing, strain_per_step_);
        counters_.next_analysis_sample = static_cast<std::int64_t>(samples_before(job_.run.strain_transient_min));
        counters_.slide_energy_at_sample = sim_->slide_energy();
        counters_.time_at_sample = sim_->time();
        micro_bytes_ = save_micro();
      }
    } catch (const std::exception& e) {
      result_.reason = e.what();
      return false;
    }
    strain_per_step_ = gdot_ * counters_.dt;
    return true;
  }

  // How often the power balance has halved dt: k when the dt being
  // integrated is numerics.dt / 2^k (1 <= k <= kMaxHalvings; halving a
  // double is exact, so the test is one of equality), else 0, and always 0
  // for a job not under the rule.
  int halvings() const {
    if (!job_.numerics.dt_auto) return 0;
    double d = job_.numerics.dt;
    for (int k = 1; k <= dt_rule::kMaxHalvings; ++k)
      if (counters_.dt == (d /= 2.0)) return k;
    return 0;
  }

  // The dt a resumed run goes on at: the job's, except that a job whose dt
  // the rule chose keeps the halvings its power balance asked for.
  double resume_dt() const { return std::ldexp(job_.numerics.dt, -halvings()); }

  // The power balance outside the bound the dt rule allows a job whose dt it
  // chose (common/dt_rule.h): the engine's energy audit since the last
  // change of dt is outside the bound, and the closure over the steady part
  // at this dt is further from zero than the bound by more than
  // kClosureSigmas of its errors. Evaluated at the stopping rule's check
  // points only, so that it depends on the sample count alone (the same bits
  // after a resume).
  bool closure_open() const {
    if (!job_.numerics.dt_auto || !st_.measurable || halvings() >= dt_rule::kMaxHalvings || !(job_.rate > 0.0))
      return false;
    const double bound = dt_rule::closure_bound(job_);
    // The engine's audit integrates the balance with the stored energy's
    // change, so a packing still storing energy (a transient, the first
    // strains after a change of dt) does not read as open; the sampled
    // closure gives the error bar.
    const double audit = sim_->energy_imbalance();
    if (!std::isfinite(audit) || std::fabs(audit) <= bound) return false;
    const Estimate c = closure_estimate(series_, st_.mser.start, job_.rate, sim_->box());
    if (!std::isfinite(c.mean) || !std::isfinite(c.stderr_)) return false;
    return std::fabs(c.mean) - dt_rule::kClosureSigmas * c.stderr_ > bound;
  }

  // The power balance's fallback: go on from the state now at half the dt.
  // The samples at the dt that was left stay in the series but not in the
  // estimates (continue_at_dt), and the budgets are recounted in steps.
  void halve_dt() {
    continue_at_dt(counters_.dt / 2.0);
    schedule();
  }

  // A change of dt (runner_checkpoint.h, the dt rule: a checkpoint taken at
  // another dt; or the power balance's halving). The strain clock starts a
  // new segment here; the sample due next stays at the strain it was due at
  // (to one new step), so the series keeps its spacing. Samples and
  // microstructure taken at the earlier dt stay in the series but not in the
  // estimates: a mixture would carry the systematic error of the dt that was
  // left (for the retry, the one that blew up).
  void continue_at_dt(double dt) {
    const double old_strain_per_step = gdot_ * counters_.dt;
    strain_per_step_ = gdot_ * dt;
    const std::int64_t s = counters_.steps;
    counters_.segment_strain += static_cast<double>(s - counters_.segment_step) * old_strain_per_step;
    counters_.segment_step = s;
    const double to_next_sample = static_cast<double>(counters_.next_sample_step - s) * old_strain_per_step;
    counters_.next_sample_step = s + steps_for(to_next_sample, strain_per_step_);
    counters_.samples_at_dt = static_cast<std::int64_t>(series_.size());
    // The steady part starts again at this dt, so a planned end goes too.
    drop_plan();
    counters_.next_analysis_sample = std::max(counters_.next_analysis_sample, counters_.samples_at_dt);
    counters_.dt = dt;
    ++counters_.dt_changes;
    micro_ = MicrostructureAccumulator(job_);
    micro_bytes_ = save_micro();
    sim_->set_dt(dt);  // also restarts the engine's energy audit
  }

  // Strain done by the run's clock (RunnerCounters).
  double strain_done() const {
    return counters_.segment_strain + static_cast<double>(counters_.steps - counters_.segment_step) * strain_per_step_;
  }

  // The step count at which strain done reaches `strain` at the current dt.
  std::int64_t step_at_strain(double strain) const {
    const double left = strain - counters_.segment_strain;
    if (!(left > 0.0)) return counters_.segment_step;
    const std::int64_t n = steps_for(left, strain_per_step_);
    const std::int64_t room = std::numeric_limits<std::int64_t>::max() - counters_.segment_step;
    return n > room ? std::numeric_limits<std::int64_t>::max() : counters_.segment_step + n;
  }

  // How many samples (at strains k * sample_spacing, k >= 1) fall before
  // `strain`; a sample within 1e-9 relative of it counts as at it, so that
  // rounding in the spacing does not move a boundary by one sample.
  std::size_t samples_before(double strain) const {
    const double k = std::ceil(strain / counters_.sample_spacing * (1.0 - 1e-9)) - 1.0;
    if (!(k > 0.0)) return 0;
    return k < 1e15 ? static_cast<std::size_t>(k) : static_cast<std::size_t>(1e15);
  }

  // Steps per sample, the budget and the transient for the job and the dt
  // being integrated. run.steps_max counts steps integrated at every dt.
  void schedule() {
    steps_per_sample_ = steps_for(counters_.sample_spacing, strain_per_step_);
    // Whichever budget binds first (the strain budget on a tie); the result's
    // note `budget` names it when it ends the run.
    budget_steps_ = step_at_strain(job_.run.strain_max);
    budget_key_ = "run.strain_max";
    if (job_.run.steps_max > 0 && job_.run.steps_max < budget_steps_) {
      budget_steps_ = job_.run.steps_max;
      budget_key_ = "run.steps_max";
    }
    if (job_.run.particle_steps_max > 0) {
      const std::int64_t s = std::max<std::int64_t>(1, job_.run.particle_steps_max / job_.n);
      if (s < budget_steps_) {
        budget_steps_ = s;
        budget_key_ = "run.particle_steps_max";
      }
    }
    transient_samples_ = samples_before(job_.run.strain_transient_min);
    samples_per_analysis_ =
        std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(job_.run.analysis_strain / counters_.sample_spacing *
                                                                    (1.0 - 1e-9))));
    if (series_.size() > 0) evaluate();
  }

  void take_sample() {
    counters_.next_sample_step = counters_.steps + steps_per_sample_;
    const double e_slide = sim_->slide_energy();
    const double t = sim_->time();
    // Mean rate over the interval; its length from the engine's clock, which
    // is right also for the first interval after a change of dt.
    const double gamma_slide = (e_slide - counters_.slide_energy_at_sample) / (t - counters_.time_at_sample);
    counters_.slide_energy_at_sample = e_slide;
    counters_.time_at_sample = t;
    if (!sampling_) return;
    append_sample(series_, sim_->measure(), counters_.steps, sim_->strain(), gamma_slide, sim_->n());
    // Microstructure: at the first scalar sample at or after each
    // analysis_strain, once past the minimum transient.
    const auto index = static_cast<std::int64_t>(series_.size()) - 1;
    if (micro_.active() && index >= counters_.next_analysis_sample) {
      micro_.sample(sim_->configuration());
      counters_.next_analysis_sample = index + static_cast<std::int64_t>(samples_per_analysis_);
      micro_bytes_ = save_micro();
    }
  }

  // The stopping rule is evaluated only at its check points, about 7 per
  // doubling of the series (stopping_rule.h): a guard against optional
  // stopping, and cheap. Depends on the sample count only.
  bool evaluate_now() {
    if (!stopping::is_check_point(series_.size())) return false;
    evaluate();
    return true;
  }

  void evaluate() {
    const std::vector<double> sigma = series_.sigma();
    const std::size_t first = first_sample_after_transient();
    st_ = SteadyState{};
    if (sigma.size() < first + 2 * analysis::kMinBlocks) {
      target_for_progress();  // a planned end is known all the same
      return;
    }
    st_.measurable = true;
    st_.mser = analysis::mser_truncation(sigma.data(), sigma.size(), first);
    st_.steady_samples = sigma.size() - st_.mser.start;
    st_.sigma = analysis::batch_means_t(sigma.data() + st_.mser.start, st_.steady_samples);
    st_.rel_error = st_.sigma.mean != 0.0 ? st_.sigma.stderr_ / std::fabs(st_.sigma.mean) : -1.0;
    target_for_progress();
  }

  // When the run will end, for the progress line: under the planned rule
  // once its end is fixed, that end; else when the error will reach the
  // target, the steady samples needed growing as (error / target)^2 (the
  // planned rule's own count, common/stopping_rule.h). Compared in double
  // first, so that a count past the (possibly saturated) budget is never
  // converted.
  void target_for_progress() {
    st_.target_steps = 0;
    st_.target_past_budget = false;
    const double target = job_.run.rel_error;
    std::size_t end = 0;  // in samples of the whole series
    if (has_plan())
      end = static_cast<std::size_t>(counters_.plan_samples);
    else if (st_.measurable && stopping::decidable(st_.sigma) && st_.rel_error > target)
      end = st_.mser.start + stopping::planned_steady_samples(st_.steady_samples, st_.rel_error, target,
                                                              kMaxPlanSamples, 1.0);
    if (end == 0) return;
    const double more = (static_cast<double>(end) - static_cast<double>(series_.size())) *
                        static_cast<double>(steps_per_sample_);
    // An end on the budget's last step is reached: the sample comes first.
    if (more <= static_cast<double>(budget_steps_ - counters_.steps))
      st_.target_steps = counters_.steps + static_cast<std::int64_t>(std::max(0.0, more));
    else
      st_.target_past_budget = true;
  }

  // Whether the rule may end the run on this estimate: past the transient
  // search's limit, and with enough batches.
  bool decidable() const { return st_.measurable && !st_.mser.at_limit && stopping::decidable(st_.sigma); }

  // The target met at a check. The planned rule looks once: at its first
  // decidable check it converges or fixes the end (common/stopping_rule.h).
  bool converged() {
    if (!decidable()) return false;
    if (!planned()) return stopping::target_met(st_.sigma, job_.run.rel_error);
    if (has_plan()) return false;
    const std::size_t steady_end =
        stopping::planned_first_look(st_.sigma, st_.steady_samples, job_.run.rel_error, kMaxPlanSamples);
    if (steady_end == 0) return true;
    counters_.plan_samples = static_cast<std::int64_t>(st_.mser.start + steady_end);
    counters_.plan_rel_error = job_.run.rel_error;
    // The last good state, when it was kept at this very sample, holds the
    // plan too: a run resumed from it has passed this check.
    if (good_counters_.steps == counters_.steps) {
      good_counters_.plan_samples = counters_.plan_samples;
      good_counters_.plan_rel_error = counters_.plan_rel_error;
    }
    target_for_progress();
    return false;
  }

  bool planned() const { return job_.run.stopping == RunParams::Stopping::planned; }

  void drop_plan() {
    counters_.plan_samples = 0;
    counters_.plan_rel_error = 0.0;
  }

  // An end is fixed (only ever under the planned rule: a sequential resume
  // drops one).
  bool has_plan() const { return counters_.plan_samples > 0; }

  bool plan_reached() const {
    return has_plan() && static_cast<std::int64_t>(series_.size()) >= counters_.plan_samples;
  }

  // The steady part is sought from here on: past strain_transient_min, and
  // among the samples at the dt being integrated.
  std::size_t first_sample_after_transient() const {
    return std::min(series_.size(),
                    std::max(transient_samples_, static_cast<std::size_t>(counters_.samples_at_dt)));
  }

  Blob save_micro() const {
    BlobWriter w;
    micro_.save(w);
    return w.finish();
  }

  RunnerCheckpoint snapshot() const {
    RunnerCheckpoint c;
    c.counters = counters_;
    c.counters.wall_s = counters_.wall_s + seconds_since(start_);
    c.series = series_;
    c.engine = sim_->save();
    c.micro = micro_bytes_;
    return c;
  }

  Blob checkpoint_now() const { return encode_checkpoint(job_, snapshot()); }

  // The state at the last healthy sample: engine and counters as they were,
  // the series cut back to that sample (they only grow).
  void remember_good_state() {
    good_engine_ = sim_->save();
    good_counters_ = counters_;
    good_samples_ = series_.size();
    good_micro_ = micro_bytes_;
    good_progress_ = current_progress();
  }

  Blob good_checkpoint() const {
    RunnerCheckpoint c;
    c.counters = good_counters_;
    c.counters.wall_s = counters_.wall_s + seconds_since(start_);
    c.series = series_;
    c.series.truncate(good_samples_);
    c.engine = good_engine_;
    c.micro = good_micro_;
    return encode_checkpoint(job_, c);
  }

  Phase phase() const {
    return strain_done() < job_.run.strain_transient_min ? Phase::transient : Phase::measuring;
  }

  Progress current_progress() const {
    Progress p;
    p.phase = sim_ ? phase() : Phase::preparing;
    // This job's own strain, as the target counts it: a warm-started job's
    // configuration arrives with its source's strain on the clock.
    p.strain = sim_ ? strain_done() : 0.0;
    p.strain_target = job_.run.strain_max;
    p.steps = counters_.steps;
    p.budget_steps = budget_steps_;
    if (st_.rel_error >= 0.0) p.rel_error = st_.rel_error;
    p.rel_error_target = job_.run.rel_error;
    p.target_steps = st_.target_steps;
    p.target_past_budget = st_.target_past_budget;
    const double t = seconds_since(loop_start_);
    p.particle_steps_per_s =
        t >= kSpeedWindow_s ? static_cast<double>(job_.n) * static_cast<double>(counters_.steps - loop_steps0_) / t : 0.0;
    return p;
  }

  void progress(Phase ph, bool force) {
    if (!hooks_.on_progress) return;
    if (!force && seconds_since(last_progress_) < hooks_.progress_interval_s) return;
    Progress p = current_progress();
    p.phase = ph;
    hooks_.on_progress(p);
    last_progress_ = Clock::now();
  }

  void pace_hooks() {
    const Phase ph = phase();
    progress(ph, ph != last_phase_);
    last_phase_ = ph;
    if (hooks_.on_checkpoint && hooks_.checkpoint_interval_s > 0.0 &&
        seconds_since(last_checkpoint_) >=
            checkpoint_interval(seconds_since(loop_start_), last_checkpoint_cost_s_, hooks_.checkpoint_interval_s)) {
      // The cost in CPU time of this thread: on a loaded machine the wall
      // time of a checkpoint includes waiting for a core, which would
      // stretch the interval for nothing.
      const double c0 = thread_cpu_s();
      hooks_.on_checkpoint(checkpoint_now(), current_progress());
      last_checkpoint_ = Clock::now();
      last_checkpoint_cost_s_ = thread_cpu_s() - c0;
    }
  }

  Result finish_invalid() {
    result_.status = Status::invalid;
    result_.wall_s = seconds_since(start_);
    return result_;
  }

  Result finish(Status status, const std::string& reason) {
    result_.status = status;
    result_.reason = reason;
    result_.provenance.simd = engine::to_string(sim_->simd_path());
    result_.provenance.threads = sim_->threads();
    result_.strain = sim_->strain();
    result_.steps = counters_.steps;
    result_.wall_s = counters_.wall_s + seconds_since(start_);
    const double loop_s = seconds_since(loop_start_);
    result_.particle_steps_per_s =
        loop_s > 0.0 ? static_cast<double>(job_.n) * static_cast<double>(session_steps_) / loop_s : 0.0;
    result_.target_met = status == Status::converged;
    if (status == Status::budget_exhausted && reason.empty() && counters_.steps >= budget_steps_)
      result_.notes["budget"] = budget_key_;
    if (counters_.dt_changes > 0)
      result_.notes["dt_change"] = "continued at dt " + number(counters_.dt) +
                                   " from strain done " + number(counters_.segment_strain) +
                                   " (" + std::to_string(counters_.segment_step) + " steps, " +
                                   std::to_string(counters_.samples_at_dt) +
                                   " samples taken before it; the steady state is sought after them)";
    if (const int k = halvings(); k > 0)
      result_.notes["dt_halved"] = "the power balance left its bound " + number(dt_rule::closure_bound(job_)) +
                                   " at dt " + number(counters_.dt * 2.0) + ": dt halved " + std::to_string(k) +
                                   (k == 1 ? " time" : " times") + " from numerics.dt " + number(job_.numerics.dt);

    if (!sampling_) {
      result_.notes["integrate_only"] = "true";
    } else if (status != Status::unstable) {
      // The estimates come from the final truncation, whatever stopped the run.
      evaluate();
      if (st_.measurable) {
        result_.steady_state_strain = series_.strain[st_.mser.start];
        estimate_observables(series_, st_.mser.start, job_, sim_->box(), result_);
        if (st_.mser.at_limit) result_.notes["transient_at_search_limit"] = "true";
        result_.stderr_confidence = stopping::kErrorConfidence;
        result_.notes["sigma_batches"] = std::to_string(st_.sigma.batches) + " of " +
                                         std::to_string(st_.sigma.batch_length) + " samples";
        if (!st_.sigma.enough) result_.notes["sigma_stderr_short"] = "true";
        result_.notes["steady_samples"] = std::to_string(series_.size() - st_.mser.start);
        // The planned rule's end, from what the checkpoint keeps (so the
        // same bits after a resume); a planned_length result meets its
        // target or not by this final estimate.
        if (has_plan()) {
          // The strain on the simulation's clock, as result.strain counts it
          // (from a warm start's strain on), projected on the series'
          // spacing when a budget ended the run first; none at rate 0.
          const auto end = static_cast<std::size_t>(counters_.plan_samples);
          const bool reached = end <= series_.size();
          const double at = reached ? series_.strain[end - 1]
                                    : series_.strain.back() + static_cast<double>(end - series_.size()) *
                                                                  counters_.sample_spacing;
          result_.notes["planned_end"] = "sample " + std::to_string(end) +
                                         (job_.rate > 0.0 ? " (strain " + number(at) + ")" : std::string()) +
                                         (reached ? "" : ", not reached");
        }
        if (status == Status::planned_length)
          result_.target_met = decidable() && stopping::target_met(st_.sigma, job_.run.rel_error);
        micro_.finish(result_);
        if (hooks_.on_snapshot && micro_.last_configuration()) hooks_.on_snapshot(*micro_.last_configuration());
      } else {
        result_.notes["steady_state"] = "none: too few samples past strain_transient_min";
      }
    }
    if (hooks_.on_progress) {
      Progress p = current_progress();
      p.phase = Phase::done;
      hooks_.on_progress(p);
    }
    return result_;
  }

  const JobSpec& job_;
  const RunHooks& hooks_;
  Result result_;
  MicrostructureAccumulator micro_;
  std::optional<Simulation> sim_;
  ScalarSeries series_;
  RunnerCounters counters_;
  SteadyState st_;

  double gdot_ = 1.0, strain_per_step_ = 0.0;
  std::int64_t steps_per_sample_ = 1, budget_steps_ = 1;
  const char* budget_key_ = "run.strain_max";
  std::size_t transient_samples_ = 0, samples_per_analysis_ = 1;
  bool sampling_ = true;

  Blob micro_bytes_;  // the accumulator's state as of its last sample
  Blob good_engine_, good_micro_;
  RunnerCounters good_counters_;
  std::size_t good_samples_ = 0;
  Progress good_progress_;

  Clock::time_point start_, loop_start_, last_progress_, last_checkpoint_;
  double last_checkpoint_cost_s_ = 0.0;  // CPU time the previous checkpoint took (checkpoint_pacing.h)
  std::int64_t loop_steps0_ = 0, session_steps_ = 0;
  Phase last_phase_ = Phase::preparing;
};

}  // namespace

Result run_job(const JobSpec& job, const RunHooks& hooks, const Blob* resume, const Configuration* start) {
  Runner runner(job, hooks);
  return runner.run(resume, start);
}

}  // namespace rheo
