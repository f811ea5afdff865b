#include "common/job_json.h"

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>

#include "common/dt_rule.h"
#include "common/json_fields.h"

namespace rheo {

const std::vector<std::string>& known_observable_groups() {
  static const std::vector<std::string> groups = {
      "flow", "contacts", "dissipation", "velocities",
      "correlations", "connectivity", "loops", "snapshot"};
  return groups;
}

namespace {

using nlohmann::json;

using JobFields = JsonFields<JobError>;

[[noreturn]] void fail(const std::string& path, const std::string& what, const json& got) {
  JobFields::fail(path, what, got);
}

}  // namespace

JobSpec job_from_json(const json& j) {
  JobSpec job;
  bool dt_auto = false;
  JobFields r(j, "job", /*list_allowed=*/true);
  job.phi = r.real("phi", true, {0.0, true, 1.0, true});
  job.rate = r.real("rate", true, Interval::at_least(0.0));

  job.n = static_cast<int>(r.integer("n", false, 4, 10'000'000, job.n));
  if (job.n % 2 != 0) fail("job.n", "must be even (half small, half large disks), >= 4", j.at("n"));

  if (const json* s = r.take("seed")) {
    if (!s->is_number_unsigned() && !(s->is_number_integer() && s->get<std::int64_t>() >= 0))
      fail("job.seed", "must be an integer in [0, 2^64)", *s);
    job.seed = s->get<std::uint64_t>();
  }

  if (const json* m = r.take("model")) {
    JobFields mr(*m, "job.model", true);
    auto& mo = job.model;
    mo.mu = mr.real("mu", false, Interval::at_least(0.0), mo.mu);
    mo.kn = mr.real("kn", false, Interval::above(0.0), mo.kn);
    mo.kt = mr.real("kt", false, Interval::at_least(0.0), mo.kt);
    mo.gamma_n = mr.real("gamma_n", false, Interval::at_least(0.0), mo.gamma_n);
    mo.zeta = mr.real("zeta", false, Interval::at_least(0.0), mo.zeta);
    mr.finish();
  }

  if (const json* nu = r.take("numerics")) {
    JobFields nr(*nu, "job.numerics", true);
    auto& num = job.numerics;
    // "auto" is resolved below, once the error target and the model are read.
    const std::optional<double> dt = nr.real_or_auto("dt", {0.0, true, 1.0, false}, num.dt);
    dt_auto = !dt;
    if (dt) num.dt = *dt;
    num.dt_auto = nr.boolean("dt_auto", num.dt_auto) || dt_auto;
    num.skin = nr.real_or_auto("skin", {0.0, true, 5.0, false}, num.skin);
    num.sort_interval = static_cast<int>(nr.integer("sort_interval", false, 0, 1'000'000, num.sort_interval));
    num.max_overlap = nr.real("max_overlap", false, {0.0, true, 2.0, false}, num.max_overlap);
    num.fire_ftol = nr.real("fire_ftol", false, {0.0, true, 1.0, false}, num.fire_ftol);
    num.fire_steps_max = static_cast<int>(nr.integer("fire_steps_max", false, 0, 100'000'000, num.fire_steps_max));
    num.retry_halve_dt = nr.boolean("retry_halve_dt", num.retry_halve_dt);
    nr.finish();
  }

  if (const json* ru = r.take("run")) {
    JobFields rr(*ru, "job.run", true);
    auto& run = job.run;
    constexpr auto kMaxInt = std::numeric_limits<std::int64_t>::max();
    run.strain_max = rr.real("strain_max", false, {0.0, true, 1e7, false}, run.strain_max);
    run.steps_max = rr.integer("steps_max", false, 0, kMaxInt, run.steps_max);
    run.particle_steps_max = rr.integer("particle_steps_max", false, 0, kMaxInt, run.particle_steps_max);
    run.strain_transient_min = rr.real("strain_transient_min", false, {0.0, false, 1e7, false}, run.strain_transient_min);
    run.rel_error = rr.real("rel_error", false, {0.0, true, 1.0, false}, run.rel_error);
    run.sample_strain = rr.real("sample_strain", false, {0.0, true, 1e3, false}, run.sample_strain);
    run.analysis_strain = rr.real("analysis_strain", false, {0.0, true, 1e3, false}, run.analysis_strain);
    if (const json* st = rr.take("stopping")) {
      const std::string v = st->is_string() ? st->get<std::string>() : std::string();
      if (v == "sequential")
        run.stopping = RunParams::Stopping::sequential;
      else if (v == "planned")
        run.stopping = RunParams::Stopping::planned;
      else
        fail("job.run.stopping", "must be \"sequential\" or \"planned\"", *st);
    }
    rr.finish();
  }

  if (const json* in = r.take("init")) {
    JobFields ir(*in, "job.init", true);
    job.init.from_file = ir.text("from_file", false);
    ir.finish();
  }

  if (const json* obs = r.take("observables")) {
    if (!obs->is_array()) fail("job.observables", "must be a list of group names", *obs);
    job.observables.clear();
    const auto& known = known_observable_groups();
    for (std::size_t k = 0; k < obs->size(); ++k) {
      const json& g = (*obs)[k];
      const std::string p = "job.observables[" + std::to_string(k) + "]";
      std::string list;
      for (const auto& name : known) list += (list.empty() ? "" : ", ") + name;
      if (!g.is_string()) fail(p, "must be one of " + list, g);
      const std::string name = g.get<std::string>();
      if (std::find(known.begin(), known.end(), name) == known.end()) fail(p, "must be one of " + list, g);
      if (job.wants(name)) fail(p, "listed twice", g);
      job.observables.push_back(name);
    }
  }
  r.finish();

  if (dt_auto) job.numerics.dt = dt_rule::auto_dt(job);

  if (job.run.strain_transient_min >= job.run.strain_max)
    fail("job.run.strain_transient_min", "must be < job.run.strain_max = " + Interval::number(job.run.strain_max),
         job.run.strain_transient_min);
  return job;
}

json job_to_json(const JobSpec& job) {
  json j;
  j["phi"] = job.phi;
  j["rate"] = job.rate;
  j["n"] = job.n;
  j["seed"] = job.seed;
  j["model"] = {{"mu", job.model.mu}, {"kn", job.model.kn}, {"kt", job.model.kt},
                {"gamma_n", job.model.gamma_n}, {"zeta", job.model.zeta}};
  j["numerics"] = {{"dt", job.numerics.dt},
                   {"skin", job.numerics.skin ? json(*job.numerics.skin) : json("auto")},
                   {"sort_interval", job.numerics.sort_interval},
                   {"max_overlap", job.numerics.max_overlap},
                   {"fire_ftol", job.numerics.fire_ftol},
                   {"fire_steps_max", job.numerics.fire_steps_max},
                   {"retry_halve_dt", job.numerics.retry_halve_dt}};
  // Only when set: the canonical form, and so the identity, of every job
  // that does not use the dt rule stays what it was before the rule existed.
  if (job.numerics.dt_auto) j["numerics"]["dt_auto"] = true;
  j["run"] = {{"strain_max", job.run.strain_max},
              {"steps_max", job.run.steps_max},
              {"particle_steps_max", job.run.particle_steps_max},
              {"strain_transient_min", job.run.strain_transient_min},
              {"rel_error", job.run.rel_error},
              {"sample_strain", job.run.sample_strain},
              {"analysis_strain", job.run.analysis_strain}};
  // Only when set, like dt_auto: the identity of every sequential job stays
  // what it was before the planned rule existed.
  if (job.run.stopping == RunParams::Stopping::planned) j["run"]["stopping"] = "planned";
  j["init"] = {{"from_file", job.init.from_file}};
  j["observables"] = job.observables;
  return j;
}

void apply_overrides(json& job, const std::vector<std::string>& assignments) {
  for (const auto& a : assignments) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0)
      throw JobError("--set " + a + ": must be key=value with a dotted key, e.g. run.strain_max=3");
    const std::string key = a.substr(0, eq), text = a.substr(eq + 1);
    json value;
    if (key == "observables") {
      value = json::array();
      if (!text.empty() && text.front() == '[') {
        value = json::parse(text, nullptr, /*allow_exceptions=*/false);
        if (value.is_discarded()) throw JobError("--set " + a + ": observables must be a JSON list or a comma list");
      } else {
        std::stringstream ss(text);
        std::string item;
        while (std::getline(ss, item, ','))
          if (!item.empty()) value.push_back(item);
      }
    } else {
      value = json::parse(text, nullptr, /*allow_exceptions=*/false);
      if (value.is_discarded()) value = text;
    }
    json* node = &job;
    std::stringstream ks(key);
    std::string part;
    std::vector<std::string> parts;
    while (std::getline(ks, part, '.')) {
      if (part.empty()) throw JobError("--set " + a + ": empty component in key '" + key + "'");
      parts.push_back(part);
    }
    for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
      if (!node->is_object()) throw JobError("--set " + a + ": '" + parts[k] + "' is not an object");
      node = &(*node)[parts[k]];
      if (node->is_null()) *node = json::object();
    }
    if (!node->is_object()) throw JobError("--set " + a + ": parent of '" + parts.back() + "' is not an object");
    (*node)[parts.back()] = value;
  }
}

json read_json_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw JobError(path + ": cannot open");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    // "parse error at line 3, column 12: syntax error ..." without the
    // library's "[json.exception.parse_error.101] " tag.
    std::string what = e.what();
    const auto tag_end = what.find("] ");
    if (what.rfind("[json.exception.", 0) == 0 && tag_end != std::string::npos) what = what.substr(tag_end + 2);
    throw JobError(path + ": not valid JSON: " + what);
  }
}

JobSpec load_job_file(const std::string& path, const std::vector<std::string>& sets) {
  json j = read_json_file(path);
  apply_overrides(j, sets);
  return job_from_json(j);
}

}  // namespace rheo
