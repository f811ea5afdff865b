#pragma once
// The job spec: plain data, every field with its documented default
// (docs/job.md, schemas/job.schema.json). No JSON here: the engine takes these
// structs directly; conversion and validation live in job_json.{h,cpp}.
//
// Units (docs/model.md): k_n = 1, small diameter d = 1, areal mass density 1.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace rheo {

// Contact and drag parameters (docs/model.md "Contact forces"). Defaults are the
// paper's; k_t is not stated there, k_t = k_n / 2 is ours.
struct ModelParams {
  double mu = 1.0;       // Coulomb friction coefficient, >= 0 (0: frictionless)
  double kn = 1.0;       // normal spring constant, > 0
  double kt = 0.5;       // tangential spring constant, >= 0
  double gamma_n = 0.1;  // normal dashpot, >= 0 (0: no dashpot)
  double zeta = 0.1;     // drag on peculiar velocity, >= 0
};

struct Numerics {
  double dt = 0.05;             // timestep (time unit sqrt(rho d^2 / k_n)), > 0
  // Set when dt came from `"dt": "auto"` (common/dt_rule.h): dt then holds the
  // rule's choice, and the run halves it when the power balance leaves the
  // bound the error target allows (docs/job.md).
  bool dt_auto = false;
  // Verlet skin in units of d, in (0, 5]; empty is "auto": chosen from the
  // rate and dt for speed (worker/engine/skin_rule.h). The skin changes only
  // how often the list is rebuilt, not which contacts exist.
  std::optional<double> skin;
  int sort_interval = 100;      // spatial sort every this many list rebuilds, >= 0 (0: never)
  double max_overlap = 0.5;     // blow-up: overlap above this fraction of the small radius
  double fire_ftol = 1e-9;      // preparation: FIRE stops when max |F| < fire_ftol
  int fire_steps_max = 200000;  // preparation: FIRE iteration cap
  bool retry_halve_dt = false;  // scheduler may retry an unstable job once with dt / 2, from its last good checkpoint
};

struct RunParams {
  double strain_max = 50.0;           // strain budget, > 0
  std::int64_t steps_max = 0;         // step budget, >= 0 (0: no step limit)
  // Cost budget in particle-steps (n x steps, every dt counted), >= 0 (0: no
  // limit): one spec can serve rates 1e-7 to 1e-2, a strain budget cannot
  // (docs/job.md). Particle-steps rather than CPU seconds, so that the step a
  // job stops at never depends on the machine (the same bits everywhere).
  std::int64_t particle_steps_max = 0;
  double strain_transient_min = 1.0;  // never measure before this strain, >= 0
  double rel_error = 0.02;            // target relative stderr of mean sigma, > 0
  double sample_strain = 0.01;        // scalar sampling interval in strain, > 0
  double analysis_strain = 0.2;       // microstructure sampling interval in strain, > 0
  // How the error target ends a run (common/stopping_rule.h, docs/result.md
  // "How a run ends"): "sequential" stops at the first check point where the
  // target is met; "planned" fixes the run's length once, from the first
  // estimate with enough batches, and runs to it (status planned_length).
  enum class Stopping { sequential, planned };
  Stopping stopping = Stopping::sequential;
};

// Where the initial configuration comes from (docs/model.md "Preparation").
struct InitSpec {
  std::string from_file;  // extended XYZ; empty: random preparation from the seed
};

struct JobSpec {
  double phi = 0.0;   // packing fraction, in (0, 1); required
  double rate = 0.0;  // shear rate gdot, >= 0; required
  int n = 10000;      // particle count, even, >= 4
  std::uint64_t seed = 1;
  ModelParams model;
  Numerics numerics;
  RunParams run;
  InitSpec init;
  // Observable groups; empty means integrate only. Default: the four below.
  std::vector<std::string> observables = {"flow", "contacts", "dissipation", "velocities"};

  bool wants(const std::string& group) const {
    for (const auto& g : observables)
      if (g == group) return true;
    return false;
  }
};

// Every group name a job may request, in canonical order.
const std::vector<std::string>& known_observable_groups();

}  // namespace rheo
