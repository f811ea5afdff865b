#include "tests/oracles/reference_loops.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "worker/geometry/lees_edwards.h"

namespace rheo::oracles {

namespace {

struct Point {
  double x, y;
};

// Even-odd rule; points on the boundary do not occur for disk centres.
bool inside(const std::vector<Point>& poly, Point p) {
  bool in = false;
  const std::size_t n = poly.size();
  for (std::size_t a = 0, b = n - 1; a < n; b = a++) {
    if ((poly[a].y > p.y) != (poly[b].y > p.y)) {
      const double xc = poly[b].x + (p.y - poly[b].y) * (poly[a].x - poly[b].x) / (poly[a].y - poly[b].y);
      if (p.x < xc) in = !in;
    }
  }
  return in;
}

}  // namespace

std::array<int, 13> reference_loop_counts(const Configuration& c, const ContactNetwork& net, int k_max) {
  if (k_max < 3 || k_max > 12) throw std::invalid_argument("reference_loop_counts: k_max must be in [3, 12]");
  const int n = net.n;
  const auto box = LeesEdwardsBox::of(c);
  // Naive pruning, sweeping until nothing changes (independent of loops.cpp).
  std::vector<char> alive(n, 1);
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<int> deg(n, 0);
    for (const Bond& b : net.bonds)
      if (alive[b.i] && alive[b.j]) ++deg[b.i], ++deg[b.j];
    for (int i = 0; i < n; ++i)
      if (alive[i] && deg[i] < 2) alive[i] = 0, changed = true;
  }
  // Adjacency with bond vectors (from a to b).
  struct Arc {
    int to;
    double dx, dy;
  };
  std::vector<std::vector<Arc>> adj(n);
  for (const Bond& b : net.bonds)
    if (alive[b.i] && alive[b.j]) {
      adj[b.i].push_back({b.j, b.dx, b.dy});
      adj[b.j].push_back({b.i, -b.dx, -b.dy});
    }
  std::array<int, 13> counts{};
  std::vector<int> path;
  std::vector<Point> pts;  // unwrapped positions along the path, from the start
  std::vector<char> on_path(n, 0);

  auto check_cycle = [&](double sx, double sy) {
    const int k = static_cast<int>(path.size());
    // Closing displacement must bring the walk home: no winding.
    if (std::hypot(sx, sy) > 1e-6) return;
    // Count each cycle once: the direction with path[1] < path[k-1].
    if (path[1] > path[k - 1]) return;
    const std::vector<Point>& poly = pts;  // the even-odd test needs no orientation
    double cx = 0, cy = 0;
    for (const Point& p : poly) cx += p.x / k, cy += p.y / k;
    const double x0 = c.x[path[0]], y0 = c.y[path[0]];
    // Another surviving particle inside?
    for (int v = 0; v < n; ++v) {
      if (!alive[v] || on_path[v]) continue;
      double dx = c.x[v] - (x0 + cx), dy = c.y[v] - (y0 + cy);
      box.minimum_image(dx, dy);
      if (inside(poly, {cx + dx, cy + dy})) return;
    }
    // A chord inside?
    for (int a = 0; a < k; ++a)
      for (const Arc& arc : adj[path[a]]) {
        if (!on_path[arc.to]) continue;
        const int b = arc.to;
        if (b == path[(a + 1) % k] || b == path[(a + k - 1) % k]) continue;
        if (inside(poly, {pts[a].x + 0.5 * arc.dx, pts[a].y + 0.5 * arc.dy})) return;
      }
    ++counts[k];
  };

  // Depth-first search of simple cycles whose smallest particle is the start.
  auto dfs = [&](auto&& self, int u, double ux, double uy) -> void {
    const int s = path[0];
    for (const Arc& arc : adj[u]) {
      const int w = arc.to;
      if (w == s && path.size() >= 3) {
        check_cycle(ux + arc.dx, uy + arc.dy);
        continue;
      }
      if (w <= s || on_path[w] || static_cast<int>(path.size()) >= k_max) continue;
      path.push_back(w);
      pts.push_back({ux + arc.dx, uy + arc.dy});
      on_path[w] = 1;
      self(self, w, ux + arc.dx, uy + arc.dy);
      on_path[w] = 0;
      path.pop_back();
      pts.pop_back();
    }
  };
  for (int s = 0; s < n; ++s) {
    if (!alive[s]) continue;
    path = {s};
    pts = {{0.0, 0.0}};
    on_path[s] = 1;
    dfs(dfs, s, 0.0, 0.0);
    on_path[s] = 0;
  }
  return counts;
}

}  // namespace rheo::oracles
