#include "worker/io/snapshot_picture.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "worker/analysis/contact_network.h"

namespace rheo::io {

namespace {

struct Rgb {
  double r, g, b;
};

// Diverging map on s in [-1, 1]: red (clockwise) - grey - blue (anticlockwise),
// the colours of the paper's Fig. 11.
Rgb diverging(double s) {
  s = std::clamp(s, -1.0, 1.0);
  const Rgb grey{0.82, 0.82, 0.82}, red{0.80, 0.08, 0.10}, blue{0.10, 0.30, 0.80};
  const Rgb& end = s < 0 ? red : blue;
  const double t = std::abs(s);
  return {grey.r + t * (end.r - grey.r), grey.g + t * (end.g - grey.g), grey.b + t * (end.b - grey.b)};
}

struct Segment {
  double x0, y0, x1, y1;
  bool sliding;
};
struct Disk {
  double x, y, r;
  Rgb fill;
};
struct Arrow {
  double x, y, dx, dy;
};

// Everything to draw, in box coordinates (y up), shared by PNG and SVG.
struct Scene {
  double L = 0;
  std::vector<Disk> disks;
  std::vector<Segment> bonds;
  std::vector<Arrow> arrows;
};

Scene build_scene(const Configuration& c, const PictureOptions& o) {
  Scene s;
  s.L = c.L;
  const int n = c.size();
  if (!(c.L > 0)) throw std::runtime_error("picture: box side L must be > 0");
  const bool has_omega = static_cast<int>(c.omega.size()) == n;
  double mean = 0, var = 0;
  if (has_omega && n > 0) {
    for (double w : c.omega) mean += w / n;
    for (double w : c.omega) var += (w - mean) * (w - mean) / n;
  }
  const double scale = o.omega_scale > 0 ? o.omega_scale : 2.0 * std::sqrt(var);
  const double frac = c.strain - std::floor(c.strain);
  const double offset = frac * c.L;  // Lees-Edwards: the image above is shifted by +offset
  for (int i = 0; i < n; ++i) {
    const double sgn = has_omega && scale > 0 ? (c.omega[i] - mean) / scale : 0.0;
    const Rgb fill = diverging(sgn);
    const double r = c.radius[i];
    s.disks.push_back({c.x[i], c.y[i], r, fill});
    // Periodic images of disks cut by the frame, so the picture tiles.
    for (int ny = -1; ny <= 1; ++ny) {
      const double y = c.y[i] + ny * c.L;
      if (y + r <= 0 || y - r >= c.L) continue;
      double x0 = c.x[i] + ny * offset;
      x0 -= c.L * std::floor(x0 / c.L);
      for (int nx = -1; nx <= 1; ++nx) {
        const double x = x0 + nx * c.L;
        if (x + r <= 0 || x - r >= c.L) continue;
        if (ny == 0 && std::abs(x - c.x[i]) < 1e-9 * c.L) continue;  // the disk itself
        s.disks.push_back({x, y, r, fill});
      }
    }
  }
  if (o.contacts) {
    const auto net = analysis::contact_network(c);
    for (const auto& b : net.bonds) {
      // Drawn from both ends, so a bond across the boundary shows on both sides.
      s.bonds.push_back({c.x[b.i], c.y[b.i], c.x[b.i] + b.dx, c.y[b.i] + b.dy, b.sliding});
      const double ex = c.x[b.i] + b.dx, ey = c.y[b.i] + b.dy;
      if (ex < 0 || ex >= c.L || ey < 0 || ey >= c.L)
        s.bonds.push_back({c.x[b.j], c.y[b.j], c.x[b.j] - b.dx, c.y[b.j] - b.dy, b.sliding});
    }
  }
  if (o.arrows && static_cast<int>(c.ux.size()) == n && static_cast<int>(c.uy.size()) == n && n > 0) {
    std::vector<double> speed(n);
    for (int i = 0; i < n; ++i) speed[i] = std::hypot(c.ux[i], c.uy[i]);
    std::vector<double> sorted = speed;
    const std::size_t k95 = static_cast<std::size_t>(0.95 * (n - 1));
    std::nth_element(sorted.begin(), sorted.begin() + k95, sorted.end());
    const double u95 = sorted[k95];
    if (u95 > 0) {
      const double f = o.arrow_length / u95;
      for (int i = 0; i < n; ++i) s.arrows.push_back({c.x[i], c.y[i], f * c.ux[i], f * c.uy[i]});
    }
  }
  return s;
}

void draw(cairo_t* cr, const Scene& s, double px_per_unit) {
  const double k = px_per_unit;
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  // Box coordinates, y up.
  cairo_translate(cr, 0, s.L * k);
  cairo_scale(cr, k, -k);
  cairo_rectangle(cr, 0, 0, s.L, s.L);
  cairo_clip(cr);
  for (const Disk& d : s.disks) {
    cairo_new_sub_path(cr);
    cairo_arc(cr, d.x, d.y, d.r, 0, 2 * M_PI);
    cairo_set_source_rgb(cr, d.fill.r, d.fill.g, d.fill.b);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    cairo_set_line_width(cr, 0.02);
    cairo_stroke(cr);
  }
  for (const Segment& b : s.bonds) {
    if (b.sliding) cairo_set_source_rgb(cr, 1.0, 0.55, 0.0);
    else cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    cairo_set_line_width(cr, b.sliding ? 0.12 : 0.07);
    cairo_move_to(cr, b.x0, b.y0);
    cairo_line_to(cr, b.x1, b.y1);
    cairo_stroke(cr);
  }
  cairo_set_source_rgb(cr, 0.0, 0.45, 0.0);
  cairo_set_line_width(cr, 0.06);
  for (const Arrow& a : s.arrows) {
    const double len = std::hypot(a.dx, a.dy);
    if (len < 1e-3) continue;
    const double ex = a.x + a.dx, ey = a.y + a.dy, ux = a.dx / len, uy = a.dy / len;
    const double head = std::min(0.3, 0.4 * len);
    cairo_move_to(cr, a.x, a.y);
    cairo_line_to(cr, ex, ey);
    cairo_move_to(cr, ex - head * (ux - 0.5 * uy), ey - head * (uy + 0.5 * ux));
    cairo_line_to(cr, ex, ey);
    cairo_line_to(cr, ex - head * (ux + 0.5 * uy), ey - head * (uy - 0.5 * ux));
    cairo_stroke(cr);
  }
}

std::string hex(const Rgb& c) {
  char buf[8];
  auto b = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", b(c.r), b(c.g), b(c.b));
  return buf;
}

}  // namespace

void write_png(const std::string& path, const Configuration& c, const PictureOptions& o) {
  const Scene s = build_scene(c, o);
  const int w = std::max(16, o.width_px);
  cairo_surface_t* surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, w);
  cairo_t* cr = cairo_create(surf);
  draw(cr, s, w / s.L);
  cairo_destroy(cr);
  const cairo_status_t st = cairo_surface_write_to_png(surf, path.c_str());
  cairo_surface_destroy(surf);
  if (st != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(path + ": cannot write PNG (" + cairo_status_to_string(st) + ")");
}

void write_svg(const std::string& path, const Configuration& c, const PictureOptions& o) {
  const Scene s = build_scene(c, o);
  const double k = std::max(16, o.width_px) / s.L;
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  auto X = [&](double x) { return x * k; };
  auto Y = [&](double y) { return (s.L - y) * k; };
  char buf[256];
  const double W = s.L * k;
  std::snprintf(buf, sizeof buf,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" viewBox=\"0 0 %.3f %.3f\">\n",
                W, W, W, W);
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" << buf;
  out << "<defs><clipPath id=\"box\"><rect x=\"0\" y=\"0\" width=\"" << W << "\" height=\"" << W
      << "\"/></clipPath>\n<marker id=\"head\" viewBox=\"0 0 10 10\" refX=\"10\" refY=\"5\" markerWidth=\"4\" "
         "markerHeight=\"4\" orient=\"auto\"><path d=\"M 0 0 L 10 5 L 0 10 z\" fill=\"#007300\"/></marker></defs>\n";
  out << "<rect x=\"0\" y=\"0\" width=\"" << W << "\" height=\"" << W << "\" fill=\"white\"/>\n";
  out << "<g clip-path=\"url(#box)\">\n<g id=\"disks\" stroke=\"#4d4d4d\" stroke-width=\"" << 0.02 * k << "\">\n";
  for (const auto& d : s.disks) {
    std::snprintf(buf, sizeof buf, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\" fill=\"%s\"/>\n", X(d.x), Y(d.y),
                  d.r * k, hex(d.fill).c_str());
    out << buf;
  }
  out << "</g>\n<g id=\"contacts\">\n";
  for (const auto& b : s.bonds) {
    std::snprintf(buf, sizeof buf,
                  "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"%s\" stroke-width=\"%.2f\"%s/>\n",
                  X(b.x0), Y(b.y0), X(b.x1), Y(b.y1), b.sliding ? "#ff8c00" : "#262626",
                  (b.sliding ? 0.12 : 0.07) * k, b.sliding ? " class=\"sliding\"" : "");
    out << buf;
  }
  out << "</g>\n<g id=\"velocities\" stroke=\"#007300\" stroke-width=\"" << 0.06 * k << "\">\n";
  for (const auto& a : s.arrows) {
    if (std::hypot(a.dx, a.dy) < 1e-3) continue;
    std::snprintf(buf, sizeof buf, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" marker-end=\"url(#head)\"/>\n",
                  X(a.x), Y(a.y), X(a.x + a.dx), Y(a.y + a.dy));
    out << buf;
  }
  out << "</g>\n</g>\n</svg>\n";
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace rheo::io
