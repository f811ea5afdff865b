#pragma once
// Contact loops by face tracing (docs/model.md "Contact loops"; docs/analysis.md).
//  1. Prune: remove particles with fewer than 2 contacts, repeatedly (rattlers
//     and dangling chains cannot bound a loop).
//  2. Order each remaining particle's contacts by bond angle (counter-
//     clockwise); the contact network of disks is planar, so this is a
//     combinatorial embedding on the torus.
//  3. Trace every face: from half-edge u->v go on along v->w, w the neighbour
//     of v that precedes u in v's counter-clockwise order. Every half-edge lies
//     on exactly one face.
//  4. A face whose bond vectors sum to zero (it does not wrap the torus) and
//     whose signed (shoelace) area is positive is a loop; its size k is the
//     number of distinct particles on it.
// Euler on the torus: V - E + F = 0 for a cellular embedding (one spanning
// network, every face a disc), so loops = contacts - particles and
// euler_defect = 0; islands and wrapping chains make it non-zero.

#include <array>

#include "worker/analysis/contact_network.h"

namespace rheo::analysis {

struct LoopStats {
  int particles = 0;  // in the pruned network
  int contacts = 0;   // in the pruned network
  int loops = 0;
  int wrapping_faces = 0;   // faces with non-zero winding (not loops)
  int negative_faces = 0;   // zero winding, negative area: outer rims of islands
  std::array<int, 10> by_size{};  // by_size[k] for k = 3..8; by_size[9]: k >= 9

  // Per particle of the pruned network (so that n_l = z/2 - 1 of the paper
  // holds with z of the same network); 0 when nothing survives pruning.
  double per_particle(int count) const { return particles > 0 ? double(count) / particles : 0.0; }
  double n_loops() const { return per_particle(loops); }
  double n_k(int k) const { return per_particle(by_size[k < 9 ? k : 9]); }
  double n3_over_nl() const { return loops > 0 ? double(by_size[3]) / loops : 0.0; }
  int euler_defect() const { return loops - (contacts - particles); }
};

// alive[i]: particle i survives pruning (degree >= 2 among survivors).
std::vector<char> prune_low_degree(const ContactNetwork& net);

LoopStats count_loops(const ContactNetwork& net);

}  // namespace rheo::analysis
