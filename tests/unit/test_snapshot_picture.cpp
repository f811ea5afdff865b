// Snapshot pictures (worker/io/snapshot_picture.h): files that open, show
// something, and hold the elements a reader expects.
#include <catch2/catch.hpp>

#include <cairo.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include "worker/analysis/contact_network.h"
#include "worker/bench/disordered_packing.h"
#include "worker/io/snapshot_picture.h"

using namespace rheo;
namespace fs = std::filesystem;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(RHEO_BINARY_DIR) / "test_output";
  fs::create_directories(dir);
  return dir / name;
}
}  // namespace

TEST_CASE("PNG: a valid file whose pixels vary") {
  auto c = bench::disordered_packing(200, 0.84, 2, 0.4);
  const auto path = scratch("picture.png");
  fs::remove(path);
  io::PictureOptions o;
  o.width_px = 300;
  io::write_png(path.string(), c, o);
  const std::string bytes = slurp(path);
  REQUIRE(bytes.size() > 8);
  CHECK(bytes.substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8));
  cairo_surface_t* img = cairo_image_surface_create_from_png(path.string().c_str());
  REQUIRE(cairo_surface_status(img) == CAIRO_STATUS_SUCCESS);
  CHECK(cairo_image_surface_get_width(img) == 300);
  const unsigned char* data = cairo_image_surface_get_data(img);
  const int stride = cairo_image_surface_get_stride(img);
  std::set<std::uint32_t> colours;
  for (int y = 0; y < 300; y += 3)
    for (int x = 0; x < 300; x += 3) {
      std::uint32_t px;
      std::memcpy(&px, data + y * stride + 4 * x, 4);
      colours.insert(px & 0xffffff);
    }
  cairo_surface_destroy(img);
  // Red, blue and grey disks, lines, arrows, background: many colours.
  CHECK(colours.size() > 20);
}

TEST_CASE("SVG: disks cut by the frame also appear at their periodic images") {
  // Box 10 without strain: a disk in the middle (1 circle), one across the
  // right edge (2: itself and x - L), one at the bottom-left corner (4: itself,
  // x + L, y + L, both).
  Configuration c;
  c.L = 10;
  c.strain = 0.0;
  c.x = {5.0, 9.8, 0.1};
  c.y = {5.0, 5.0, 0.1};
  c.radius = {0.5, 0.5, 0.5};
  const auto path = scratch("images.svg");
  io::write_svg(path.string(), c);
  CHECK(count(slurp(path), "<circle ") == 1 + 2 + 4);
  // With an offset of 2.5 the image above of the corner disk is at x = 2.6,
  // inside the frame in x: that disk shows at (0.1, 0.1), (10.1, 0.1) and
  // (2.6, 10.1) only.
  c.strain = 3.25;
  io::write_svg(path.string(), c);
  CHECK(count(slurp(path), "<circle ") == 1 + 2 + 3);
}

TEST_CASE("SVG: XML with a circle for every particle, contact lines and arrows") {
  auto c = bench::disordered_packing(120, 0.84, 5, 0.0);
  const auto net = analysis::contact_network(c);
  for (std::size_t k = 0; k < net.bonds.size(); ++k)
    c.contacts.push_back({net.bonds[k].i, net.bonds[k].j, 1.0, 0.1, k % 4 == 0});
  const auto path = scratch("picture.svg");
  io::write_svg(path.string(), c);
  const std::string s = slurp(path);
  CHECK(s.rfind("<?xml", 0) == 0);
  CHECK(s.find("<svg xmlns=\"http://www.w3.org/2000/svg\"") != std::string::npos);
  CHECK(s.find("</svg>") != std::string::npos);
  CHECK(count(s, "<circle ") >= c.size());
  CHECK(count(s, "class=\"sliding\"") >= static_cast<int>((net.bonds.size() + 3) / 4));
  CHECK(count(s, "marker-end") == c.size());  // every particle moves
  // Tags balance: every <g> is closed.
  CHECK(count(s, "<g") == count(s, "</g>"));
}

TEST_CASE("a picture of an unwritable path fails with the path") {
  auto c = bench::disordered_packing(20, 0.8, 1);
  CHECK_THROWS_WITH(io::write_png("/nonexistent/dir/p.png", c), Catch::Contains("/nonexistent/dir/p.png"));
  CHECK_THROWS_WITH(io::write_svg("/nonexistent/dir/p.svg", c), Catch::Contains("/nonexistent/dir/p.svg"));
}
