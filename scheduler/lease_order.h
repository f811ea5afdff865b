#pragma once
// The broker's choice among the jobs the queue may hand out next
// (Store::lease_next's QueuePick): the lpt order of scheduler/schedule.h,
// with run times from the cost model learned from the store's finished jobs,
// so the longest jobs (and chains) start first and the sweep's makespan is
// not the sum of its slow tail. Each phi with nothing started yet first gets
// its highest-rate job. Warm-start chains stay intact: the store only offers
// jobs the chain does not hold back, and a chain's head counts with the
// queued jobs below it.
//
// Cost: per lease, the candidates (at most 256 from each end of the sweep's
// queue, Store::lease_next), one query of the results (a few JSON fields
// each) and one of the jobs at each candidate phi, and a cost-model
// prediction for each queued job of the candidates' chains; in lease_next's
// read snapshot, outside the write lock.

#include "scheduler/store.h"

namespace rheo {

QueuePick lpt_pick(const Store& store);

}  // namespace rheo
