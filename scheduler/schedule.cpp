#include "scheduler/schedule.h"

#include <algorithm>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>

#include "scheduler/warm_start.h"

namespace rheo::schedule {

const char* to_string(Order o) { return o == Order::lpt ? "lpt" : "rate"; }

Order order_from_string(const std::string& field, const std::string& s) {
  if (s == "lpt") return Order::lpt;
  if (s == "rate") return Order::rate;
  throw std::invalid_argument(field + ": must be lpt or rate (got \"" + s + "\")");
}

void link_chains(std::vector<Task>& tasks, const std::vector<JobSpec>& jobs, const std::vector<bool>& warm) {
  // A chain never spans two phi values (same_chain compares phi exactly), so
  // each task looks only among the tasks of its phi, in index order: the
  // same predecessor as a scan of all tasks, at the cost of one phi's.
  std::map<double, std::vector<std::size_t>> by_phi;
  for (std::size_t k = 0; k < tasks.size(); ++k) by_phi[jobs[k].phi].push_back(k);
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    tasks[k].after.reset();
    if (!warm[k]) continue;
    std::optional<std::size_t> best;
    for (std::size_t j : by_phi[jobs[k].phi]) {
      if (j == k || !warm_start::same_chain(jobs[j], jobs[k]) || !(jobs[j].rate > jobs[k].rate)) continue;
      if (!best || jobs[j].rate < jobs[*best].rate) best = j;
    }
    tasks[k].after = best;
  }
}

std::vector<double> chain_priority(const std::vector<Task>& tasks) {
  // Chains are paths (each task has at most one predecessor, and the rates
  // fall along it), so a task's priority is its seconds plus its
  // successors': add each task's seconds to itself and every predecessor.
  std::vector<double> p(tasks.size(), 0.0);
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    std::optional<std::size_t> j = k;
    for (std::size_t hops = 0; j && hops <= tasks.size(); ++hops) {
      p[*j] += tasks[k].seconds;
      j = tasks[*j].after;
    }
  }
  return p;
}

std::vector<std::size_t> queue_order(const std::vector<Task>& tasks, Order order, const std::set<double>& started) {
  std::vector<std::size_t> idx(tasks.size());
  for (std::size_t k = 0; k < idx.size(); ++k) idx[k] = k;
  const auto by_rate = [&](std::size_t a, std::size_t b) {
    return std::make_tuple(-tasks[a].rate, tasks[a].phi, tasks[a].job_id) <
           std::make_tuple(-tasks[b].rate, tasks[b].phi, tasks[b].job_id);
  };
  std::sort(idx.begin(), idx.end(), by_rate);
  if (order == Order::rate) return idx;

  // One early point per phi not yet started: its highest-rate task, in the
  // rate order (the first task of that phi in idx).
  std::set<double> seen = started;
  for (const Task& t : tasks)
    if (t.running) seen.insert(t.phi);
  std::vector<std::size_t> out;
  std::vector<bool> taken(tasks.size(), false);
  for (std::size_t k : idx) {
    if (seen.count(tasks[k].phi) || tasks[k].after) continue;
    seen.insert(tasks[k].phi);
    out.push_back(k);
    taken[k] = true;
  }
  const std::vector<double> prio = chain_priority(tasks);
  std::vector<std::size_t> rest;
  for (std::size_t k : idx)
    if (!taken[k]) rest.push_back(k);
  std::stable_sort(rest.begin(), rest.end(), [&](std::size_t a, std::size_t b) { return prio[a] > prio[b]; });
  out.insert(out.end(), rest.begin(), rest.end());
  return out;
}

Schedule list_schedule(const std::vector<Task>& tasks, const std::vector<std::size_t>& order, int workers) {
  const std::size_t n = tasks.size();
  Schedule s;
  s.start.assign(n, 0.0);
  s.finish.assign(n, 0.0);
  s.worker.assign(n, -1);
  std::vector<double> free_at(static_cast<std::size_t>(std::max(workers, 1)), 0.0);
  std::vector<bool> done(n, false);
  std::size_t left = n;
  // Running tasks hold a worker each from time 0 (more of them than workers
  // cannot happen in a real queue; extra ones queue like the rest).
  std::size_t w_next = 0;
  for (std::size_t k = 0; k < n && w_next < free_at.size(); ++k) {
    if (!tasks[k].running) continue;
    s.worker[k] = static_cast<int>(w_next);
    s.finish[k] = free_at[w_next] = tasks[k].seconds;
    done[k] = true;
    --left;
    ++w_next;
  }
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::size_t first = 0;  // order[..first) are all scheduled: the scans below start after them
  while (left > 0) {
    const auto w = static_cast<std::size_t>(std::min_element(free_at.begin(), free_at.end()) - free_at.begin());
    const double t = free_at[w];
    while (first < order.size() && done[order[first]]) ++first;
    std::optional<std::size_t> pick;
    double earliest = inf;  // the earliest time some waiting task becomes ready
    for (std::size_t i = first; i < order.size(); ++i) {
      const std::size_t k = order[i];
      if (done[k]) continue;
      const auto& a = tasks[k].after;
      const double ready = !a ? 0.0 : (done[*a] ? s.finish[*a] : inf);
      if (ready <= t) {
        pick = k;
        break;
      }
      earliest = std::min(earliest, ready);
    }
    if (!pick) {
      if (earliest == inf) {
        // Every task left waits on one that is not scheduled (a cycle, or a
        // predecessor missing from `order`): run them unchained rather than never.
        for (std::size_t k : order)
          if (!done[k]) {
            pick = k;
            break;
          }
        if (!pick) break;
      } else {
        free_at[w] = earliest;
        continue;
      }
    }
    const std::size_t k = *pick;
    s.worker[k] = static_cast<int>(w);
    s.start[k] = t;
    s.finish[k] = t + tasks[k].seconds;
    free_at[w] = s.finish[k];
    done[k] = true;
    --left;
  }
  for (std::size_t k = 0; k < n; ++k) s.makespan = std::max(s.makespan, s.finish[k]);
  return s;
}

}  // namespace rheo::schedule
