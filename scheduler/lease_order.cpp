#include "scheduler/lease_order.h"

#include <map>

#include "common/job_json.h"
#include "scheduler/plan.h"
#include "scheduler/warm_start.h"

namespace rheo {

QueuePick lpt_pick(const Store& store) {
  return [&store](const std::vector<QueuedJob>& candidates) -> std::size_t {
    if (candidates.size() < 2) return 0;
    std::vector<PlanItem> items;
    for (const QueuedJob& q : candidates) {
      PlanItem it;
      it.job_id = q.job_id;
      it.job = job_from_json(q.spec);
      it.warm_start = q.warm_start;
      items.push_back(std::move(it));
    }
    // Per phi: whether anything has started, and the queued jobs of the
    // candidates' chains below them (they wait for the candidate).
    std::set<double> started;
    std::map<double, std::vector<PhiJob>> at_phi;
    for (const PlanItem& it : items)
      if (!at_phi.count(it.job.phi)) at_phi[it.job.phi] = store.jobs_above(it.job.phi, -1.0);
    std::set<std::string> seen;
    for (const PlanItem& it : items) seen.insert(it.job_id);
    const std::size_t n_candidates = items.size();
    for (const auto& [phi, jobs] : at_phi) {
      for (const PhiJob& j : jobs) {
        if (j.state != JobState::queued) started.insert(phi);
        if (j.state != JobState::queued || seen.count(j.job_id)) continue;
        const JobSpec spec = job_from_json(j.spec);
        for (std::size_t k = 0; k < n_candidates; ++k) {
          if (!items[k].warm_start || !warm_start::same_chain(items[k].job, spec) ||
              !(spec.rate < items[k].job.rate))
            continue;
          PlanItem below;
          below.job_id = j.job_id;
          below.job = spec;
          below.warm_start = true;
          items.push_back(std::move(below));
          seen.insert(j.job_id);
          break;
        }
      }
    }
    const cost::Model model(store.cost_observations());
    const Plan plan = make_plan(model, std::move(items), 1, schedule::Order::lpt, started);
    for (std::size_t k : plan.queue)
      if (k < n_candidates) return k;
    return 0;
  };
}

}  // namespace rheo
