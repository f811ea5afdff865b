#include "worker/analysis/loops.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace rheo::analysis {

std::vector<char> prune_low_degree(const ContactNetwork& net) {
  // Queue-based peeling: removing a particle lowers its neighbours' degrees,
  // and any that fall below 2 are removed in turn.
  std::vector<int> degree(net.n, 0);
  std::vector<std::vector<int>> adj(net.n);
  for (const Bond& b : net.bonds) {
    ++degree[b.i];
    ++degree[b.j];
    adj[b.i].push_back(b.j);
    adj[b.j].push_back(b.i);
  }
  std::vector<char> alive(net.n, 1);
  std::vector<int> queue;
  for (int i = 0; i < net.n; ++i)
    if (degree[i] < 2) {
      alive[i] = 0;
      queue.push_back(i);
    }
  while (!queue.empty()) {
    const int i = queue.back();
    queue.pop_back();
    for (int j : adj[i])
      if (alive[j] && --degree[j] < 2) {
        alive[j] = 0;
        queue.push_back(j);
      }
  }
  return alive;
}

LoopStats count_loops(const ContactNetwork& net) {
  LoopStats s;
  const std::vector<char> alive = prune_low_degree(net);
  // Half-edges 2e (i -> j, +d) and 2e+1 (j -> i, -d) of the surviving bonds.
  std::vector<Bond> bonds;
  for (const Bond& b : net.bonds)
    if (alive[b.i] && alive[b.j]) bonds.push_back(b);
  s.contacts = static_cast<int>(bonds.size());
  s.particles = static_cast<int>(std::count(alive.begin(), alive.end(), 1));
  const int nh = 2 * s.contacts;
  std::vector<int> origin(nh), target(nh);
  std::vector<double> hx(nh), hy(nh), angle(nh);
  for (int e = 0; e < s.contacts; ++e) {
    const Bond& b = bonds[e];
    origin[2 * e] = b.i, target[2 * e] = b.j, hx[2 * e] = b.dx, hy[2 * e] = b.dy;
    origin[2 * e + 1] = b.j, target[2 * e + 1] = b.i, hx[2 * e + 1] = -b.dx, hy[2 * e + 1] = -b.dy;
  }
  for (int h = 0; h < nh; ++h) angle[h] = std::atan2(hy[h], hx[h]);
  // Outgoing half-edges of each particle in counter-clockwise order (CSR).
  std::vector<int> start(net.n + 1, 0);
  for (int h = 0; h < nh; ++h) ++start[origin[h] + 1];
  for (int i = 0; i < net.n; ++i) start[i + 1] += start[i];
  std::vector<int> fan(nh);
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int h = 0; h < nh; ++h) fan[fill[origin[h]]++] = h;
  }
  std::vector<int> slot(nh);
  for (int i = 0; i < net.n; ++i) {
    auto first = fan.begin() + start[i], last = fan.begin() + start[i + 1];
    std::sort(first, last, [&](int a, int b) { return angle[a] != angle[b] ? angle[a] < angle[b] : a < b; });
    for (int k = start[i]; k < start[i + 1]; ++k) slot[fan[k]] = k;
  }
  // next(u->v) = v->w where v->w precedes v->u counter-clockwise around v:
  // walking so, the face lies on the left and a loop is traced anticlockwise.
  auto next = [&](int h) {
    const int twin = h ^ 1;
    const int v = origin[twin];
    const int k = slot[twin] == start[v] ? start[v + 1] - 1 : slot[twin] - 1;
    return fan[k];
  };
  // A face that wraps the torus sums to a non-zero lattice vector (length
  // >= L, more than two bonds); a contractible one to rounding (~1e-13).
  double longest = 0.0;
  for (const Bond& b : bonds) longest = std::max(longest, std::hypot(b.dx, b.dy));
  std::vector<char> visited(nh, 0);
  std::vector<int> stamp(net.n, -1);
  int face_id = 0;
  for (int h0 = 0; h0 < nh; ++h0) {
    if (visited[h0]) continue;
    double px = 0, py = 0, area2 = 0;  // unwrapped walk and twice its area
    int distinct = 0;
    int h = h0;
    do {
      visited[h] = 1;
      if (stamp[origin[h]] != face_id) {
        stamp[origin[h]] = face_id;
        ++distinct;
      }
      area2 += px * hy[h] - py * hx[h];  // shoelace: p_k x p_{k+1} = p_k x d_k
      px += hx[h];
      py += hy[h];
      h = next(h);
    } while (h != h0);
    ++face_id;
    if (std::hypot(px, py) > 0.5 * longest) {
      ++s.wrapping_faces;
    } else if (area2 > 0.0) {
      ++s.loops;
      ++s.by_size[std::min(distinct, 9)];
    } else {
      ++s.negative_faces;
    }
  }
  return s;
}

}  // namespace rheo::analysis
