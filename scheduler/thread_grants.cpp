#include "scheduler/thread_grants.h"

#include <algorithm>

namespace rheo {

std::map<std::string, int> grant_threads(const std::vector<WorkerCores>& workers, int max_threads) {
  std::map<std::string, int> spare;                     // host -> idle cores
  std::map<std::string, std::vector<const WorkerCores*>> running;  // host -> running workers
  for (const auto& w : workers) {
    if (w.running) running[w.host].push_back(&w);
    else if (w.idle) spare[w.host] += std::max(0, w.cores);
  }
  std::map<std::string, int> grants;
  for (auto& [host, list] : running) {
    std::sort(list.begin(), list.end(), [](auto* a, auto* b) { return a->identity < b->identity; });
    const int extra = spare.count(host) ? spare[host] : 0;
    const int n = static_cast<int>(list.size());
    for (int k = 0; k < n; ++k) {
      const int share = extra / n + (k < extra % n ? 1 : 0);
      const WorkerCores& w = *list[k];
      const int useful = std::max(w.cores, w.particles / kParticlesPerLentThread);
      grants[w.identity] = std::clamp(std::min(w.cores + share, useful), 1, max_threads);
    }
  }
  return grants;
}

}  // namespace rheo
