// worker/run/checkpoint_pacing.h: a killed worker loses the work since its
// last checkpoint; the interval keeps that under 2 % of the work done or the
// configured maximum (60 s by default), whichever is less, with floors that
// keep checkpoints under 1 % of the run time and at most two a second.
#include <catch2/catch.hpp>

#include "worker/run/checkpoint_pacing.h"

using namespace rheo;

TEST_CASE("checkpoint pacing: 2 % of the elapsed time, between the floors and the maximum", "[run]") {
  // Early in a job: the 0.5 s floor (the 2 % rule would checkpoint constantly).
  CHECK(checkpoint_interval(1.0, 0.0, 60.0) == 0.5);
  // After 100 s: 2 s, so a kill then loses 2 s of 100 (2 %), where the old
  // fixed 60 s lost everything.
  CHECK(checkpoint_interval(100.0, 0.001, 60.0) == Approx(2.0));
  // After an hour the 60 s maximum holds: a kill loses at most 60 s.
  CHECK(checkpoint_interval(3600.0, 0.001, 60.0) == 60.0);
  // A checkpoint that took 0.1 s is not repeated within 10 s: at most 1 %.
  CHECK(checkpoint_interval(100.0, 0.1, 60.0) == Approx(10.0));
  // A configured maximum below the floors wins (tests use 0.2 s).
  CHECK(checkpoint_interval(1.0, 0.0, 0.2) == 0.2);
}

TEST_CASE("checkpoint pacing: the loss bound holds at every kill time", "[run]") {
  // Simulate a job checkpointing whenever the interval has passed, with a
  // checkpoint cost of 1 ms, and a kill at every 0.1 s: the work since the
  // last checkpoint is at most max(2 % of the elapsed time, the 0.5 s floor),
  // and never more than 60 s.
  const double cost = 0.001, dt = 0.01;
  double last = 0.0, worst_fraction_late = 0.0, worst_abs = 0.0;
  for (double t = dt; t < 20000.0; t += dt) {
    if (t - last >= checkpoint_interval(t, cost, 60.0)) last = t;
    const double lost = t - last;
    worst_abs = std::max(worst_abs, lost);
    if (t > 25.0) worst_fraction_late = std::max(worst_fraction_late, lost / t);  // past the 0.5 s floor
  }
  CHECK(worst_abs <= 60.0 + dt);
  CHECK(worst_fraction_late <= kCheckpointLossFraction + 1e-3);
}
