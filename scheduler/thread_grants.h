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
  int particles = 0;     // N of the job it runs (0: unknown, nothing is lent)
};

// A job is lent threads only up to one per this many particles: below that a
// step's work per thread (microseconds) is smaller than the cost of waking a
// teammate, and a small job runs slower on more threads (docs/performance.md,
// "Vector kernel and threads").
inline constexpr int kParticlesPerLentThread = 1000;

// Engine threads for every running worker: its own cores plus an equal share
// of the cores of the idle workers on its host (the remainder to the first
// running workers in identity order), at most `max_threads` and never more
// lent threads than the job's size uses (kParticlesPerLentThread). Workers
// that neither run nor idle (connected, between jobs) lend nothing.
std::map<std::string, int> grant_threads(const std::vector<WorkerCores>& workers, int max_threads);

}  // namespace rheo
