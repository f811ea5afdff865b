#include "common/job_json.h"

#include <cmath>
#include <fstream>
#include <algorithm>
#include <limits>
#include <set>
#include <sstream>

namespace rheo {

const std::vector<std::string>& known_observable_groups() {
  static const std::vector<std::string> groups = {
      "flow", "contacts", "dissipation", "velocities",
      "correlations", "connectivity", "loops", "snapshot"};
  return groups;
}

namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& path, const std::string& what, const json& got) {
  std::string g = got.dump();
  if (g.size() > 60) g = g.substr(0, 57) + "...";
  throw JobError(path + ": " + what + " (got " + g + ")");
}

std::string fmt_num(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

// A reader walks one JSON object, takes the keys it knows and, at the end,
// rejects any it did not take.
class ObjectReader {
 public:
  ObjectReader(const json& obj, std::string path) : obj_(obj), path_(std::move(path)) {
    if (!obj_.is_object()) fail(path_, "must be an object", obj_);
  }

  // Real number in a range given by bounds and whether each is open.
  void real(const char* key, double& out, double lo, bool lo_open, double hi, bool hi_open,
            bool required = false) {
    const json* v = take(key, required);
    if (!v) return;
    const std::string p = sub(key);
    if (!v->is_number()) fail(p, "must be a number" + range_text(lo, lo_open, hi, hi_open), *v);
    const double x = v->get<double>();
    const bool ok = std::isfinite(x) && (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
    if (!ok) fail(p, "must be" + range_text(lo, lo_open, hi, hi_open), *v);
    out = x;
  }

  // The string "auto" (out left empty) or a real number in the range.
  void real_or_auto(const char* key, std::optional<double>& out, double lo, bool lo_open, double hi, bool hi_open) {
    const json* v = take(key, false);
    if (!v) return;
    const std::string what = "must be \"auto\" or a number" + range_text(lo, lo_open, hi, hi_open);
    if (v->is_string() && v->get<std::string>() == "auto") {
      out.reset();
      return;
    }
    if (!v->is_number()) fail(sub(key), what, *v);
    const double x = v->get<double>();
    const bool ok = std::isfinite(x) && (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
    if (!ok) fail(sub(key), what, *v);
    out = x;
  }

  void integer(const char* key, std::int64_t& out, std::int64_t lo, std::int64_t hi) {
    const json* v = take(key, false);
    if (!v) return;
    const std::string p = sub(key);
    const std::string range = " in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (!v->is_number_integer()) fail(p, "must be an integer" + range, *v);
    const std::int64_t x = v->is_number_unsigned()
                               ? static_cast<std::int64_t>(std::min<std::uint64_t>(
                                     v->get<std::uint64_t>(), std::numeric_limits<std::int64_t>::max()))
                               : v->get<std::int64_t>();
    if (x < lo || x > hi) fail(p, "must be an integer" + range, *v);
    out = x;
  }

  void boolean(const char* key, bool& out) {
    const json* v = take(key, false);
    if (!v) return;
    if (!v->is_boolean()) fail(sub(key), "must be true or false", *v);
    out = v->get<bool>();
  }

  void string(const char* key, std::string& out) {
    const json* v = take(key, false);
    if (!v) return;
    if (!v->is_string()) fail(sub(key), "must be a string", *v);
    out = v->get<std::string>();
  }

  const json* object(const char* key) { return take(key, false); }

  std::string sub(const std::string& key) const { return path_ + "." + key; }

  void finish() const {
    for (auto it = obj_.begin(); it != obj_.end(); ++it)
      if (!taken_.count(it.key()))
        fail(sub(it.key()), "unknown key; allowed: " + allowed(), it.value());
  }

 private:
  const json* take(const char* key, bool required) {
    known_.push_back(key);
    taken_.insert(key);
    auto it = obj_.find(key);
    if (it == obj_.end()) {
      if (required) throw JobError(sub(key) + ": required");
      return nullptr;
    }
    return &*it;
  }

  std::string allowed() const {
    std::string s;
    for (const auto& k : known_) s += (s.empty() ? "" : ", ") + k;
    return s;
  }

  static std::string range_text(double lo, bool lo_open, double hi, bool hi_open) {
    const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
    if (has_lo && has_hi)
      return std::string(" in ") + (lo_open ? "(" : "[") + fmt_num(lo) + ", " + fmt_num(hi) + (hi_open ? ")" : "]");
    if (has_lo) return std::string(lo_open ? " > " : " >= ") + fmt_num(lo);
    if (has_hi) return std::string(hi_open ? " < " : " <= ") + fmt_num(hi);
    return "";
  }

  const json& obj_;
  std::string path_;
  std::vector<std::string> known_;
  std::set<std::string> taken_;
};

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

JobSpec job_from_json(const json& j) {
  JobSpec job;
  ObjectReader r(j, "job");
  r.real("phi", job.phi, 0.0, true, 1.0, true, /*required=*/true);
  r.real("rate", job.rate, 0.0, false, kInf, false, /*required=*/true);

  std::int64_t n = job.n;
  r.integer("n", n, 4, 10'000'000);
  if (n % 2 != 0) fail("job.n", "must be even (half small, half large disks), >= 4", j.at("n"));
  job.n = static_cast<int>(n);

  if (const json* s = r.object("seed")) {
    if (!s->is_number_unsigned() && !(s->is_number_integer() && s->get<std::int64_t>() >= 0))
      fail("job.seed", "must be an integer in [0, 2^64)", *s);
    job.seed = s->get<std::uint64_t>();
  }

  if (const json* m = r.object("model")) {
    ObjectReader mr(*m, "job.model");
    mr.real("mu", job.model.mu, 0.0, false, kInf, false);
    mr.real("kn", job.model.kn, 0.0, true, kInf, false);
    mr.real("kt", job.model.kt, 0.0, false, kInf, false);
    mr.real("gamma_n", job.model.gamma_n, 0.0, false, kInf, false);
    mr.real("zeta", job.model.zeta, 0.0, false, kInf, false);
    mr.finish();
  }

  if (const json* nu = r.object("numerics")) {
    ObjectReader nr(*nu, "job.numerics");
    nr.real("dt", job.numerics.dt, 0.0, true, 1.0, false);
    nr.real_or_auto("skin", job.numerics.skin, 0.0, true, 5.0, false);
    std::int64_t si = job.numerics.sort_interval;
    nr.integer("sort_interval", si, 0, 1'000'000);
    job.numerics.sort_interval = static_cast<int>(si);
    nr.real("max_overlap", job.numerics.max_overlap, 0.0, true, 2.0, false);
    nr.real("fire_ftol", job.numerics.fire_ftol, 0.0, true, 1.0, false);
    std::int64_t fs = job.numerics.fire_steps_max;
    nr.integer("fire_steps_max", fs, 0, 100'000'000);
    job.numerics.fire_steps_max = static_cast<int>(fs);
    nr.boolean("retry_halve_dt", job.numerics.retry_halve_dt);
    nr.finish();
  }

  if (const json* ru = r.object("run")) {
    ObjectReader rr(*ru, "job.run");
    rr.real("strain_max", job.run.strain_max, 0.0, true, 1e7, false);
    rr.integer("steps_max", job.run.steps_max, 0, std::numeric_limits<std::int64_t>::max());
    rr.integer("particle_steps_max", job.run.particle_steps_max, 0, std::numeric_limits<std::int64_t>::max());
    rr.real("strain_transient_min", job.run.strain_transient_min, 0.0, false, 1e7, false);
    rr.real("rel_error", job.run.rel_error, 0.0, true, 1.0, false);
    rr.real("sample_strain", job.run.sample_strain, 0.0, true, 1e3, false);
    rr.real("analysis_strain", job.run.analysis_strain, 0.0, true, 1e3, false);
    rr.finish();
  }

  if (const json* in = r.object("init")) {
    ObjectReader ir(*in, "job.init");
    ir.string("from_file", job.init.from_file);
    ir.finish();
  }

  if (const json* obs = r.object("observables")) {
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

  if (job.run.strain_transient_min >= job.run.strain_max)
    fail("job.run.strain_transient_min", "must be < job.run.strain_max = " + fmt_num(job.run.strain_max),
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
  j["run"] = {{"strain_max", job.run.strain_max},
              {"steps_max", job.run.steps_max},
              {"particle_steps_max", job.run.particle_steps_max},
              {"strain_transient_min", job.run.strain_transient_min},
              {"rel_error", job.run.rel_error},
              {"sample_strain", job.run.sample_strain},
              {"analysis_strain", job.run.analysis_strain}};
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

}  // namespace rheo
