#pragma once
// Threads at the tail of a sweep (docs/protocol.md, "Threads at the tail of
// a sweep"). When fewer jobs remain than workers, the idle workers' cores
// go to the jobs still running on the same host: a job's bits do not depend
// on its thread count (docs/model.md, "Contact kernel and threads"), so the
// slowest, low-rate jobs of a sweep may use every core without changing a
// result. The decision is a pure function of the broker's table of workers.

#include <map>
#include <string>
#include <vector>

namespace rheo {

struct WorkerCores {
  std::string identity;  // the broker's key for the worker (routing identity)
  std::string host;      // from hello: cores are shared only within a host
  int cores = 1;         // from hello: the engine threads the worker was started with
  bool running = false;  // holds a job
  bool idle = false;     // asked for a job and the queue had none for it
};

// Engine threads for every running worker: its own cores plus an equal share
// of the cores of the idle workers on its host (the remainder to the first
// running workers in identity order), at most `max_threads`. Workers that
// neither run nor idle (connected, between jobs) lend nothing.
std::map<std::string, int> grant_threads(const std::vector<WorkerCores>& workers, int max_threads);

}  // namespace rheo
