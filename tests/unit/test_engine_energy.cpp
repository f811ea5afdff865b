// With drag, dashpot and sliding off (zeta = gamma_n = 0, mu large) and no
// shear, the equations conserve E = kinetic + rotational + normal spring +
// tangential spring energy (docs/model.md "Contact forces": the tangential spring
// does work -k_t xi v_t, exactly its energy change). Velocity Verlet keeps the
// error bounded and O(dt^2): halving dt quarters the energy drift. The
// packing is jammed (phi = 0.88) and moves only slightly, so contacts neither
// open nor slide (an opening contact would dissipate its spring energy).
#include <catch2/catch.hpp>

#include <cmath>

#include "tests/unit/test_engine_support.h"
#include "worker/engine/simulation.h"
#include "worker/engine/simulation_impl.h"
#include "worker/geometry/lees_edwards.h"

using namespace rheo;
using namespace rheo::engine;
using namespace rheo::engine::testing;

namespace {


struct Drift {
  double max_error;  // max |E(t) - E(0)| / K(0) over the run (K: kinetic + rotational)
  double slide;      // energy lost to sliding or opening (must stay 0)
  int loaded;        // contacts with a loaded tangential spring at the end
};

Drift energy_drift(double dt) {
  JobSpec job = small_job(64, 0.88, 0.0);
  job.model.zeta = 0.0;
  job.model.gamma_n = 0.0;
  job.model.mu = 1e6;
  job.numerics.dt = dt;
  Simulation sim = Simulation::prepare(job);
  // Kick the jammed packing: random velocities and spins from a fixed seed.
  auto& st = sim.internals().st;
  std::mt19937_64 rng(3);
  for (int i = 0; i < st.size(); ++i) {
    st.ux[i] = 1e-4 * (uniform01(rng) - 0.5);
    st.uy[i] = 1e-4 * (uniform01(rng) - 0.5);
    st.omega[i] = 2e-4 * (uniform01(rng) - 0.5);
  }
  const double e0 = sim.stored_energy();
  double k0 = 0.0;
  for (int i = 0; i < st.size(); ++i)
    k0 += 0.5 * st.mass[i] * (st.ux[i] * st.ux[i] + st.uy[i] * st.uy[i]) + 0.5 / st.inv_inertia[i] * st.omega[i] * st.omega[i];
  double worst = 0.0;
  const double t_end = 200.0;
  while (sim.time() < t_end - 1e-9) {
    sim.step();
    worst = std::max(worst, std::fabs(sim.stored_energy() - e0) / k0);
  }
  int loaded = 0;
  for (double xi : sim.internals().nl.xi) loaded += xi != 0.0;
  return {worst, sim.slide_energy(), loaded};
}

}  // namespace

TEST_CASE("energy drift without dissipation shrinks as dt^2", "[engine][energy]") {
  const double dts[] = {0.08, 0.04, 0.02};
  double err[3];
  for (int k = 0; k < 3; ++k) {
    const Drift d = energy_drift(dts[k]);
    INFO("dt " << dts[k] << " drift " << d.max_error);
    CHECK(d.slide == 0.0);
    CHECK(d.loaded > 60);  // the tangential springs take part
    err[k] = d.max_error;
  }
  // Least-squares slope of log err against log dt.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int k = 0; k < 3; ++k) {
    const double lx = std::log(dts[k]), ly = std::log(err[k]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  const double slope = (3 * sxy - sx * sy) / (3 * sxx - sx * sx);
  INFO("errors " << err[0] << " " << err[1] << " " << err[2] << " slope " << slope);
  CHECK(slope == Approx(2.0).margin(0.3));
  CHECK(err[2] < 1e-3);  // and small in absolute terms
}
