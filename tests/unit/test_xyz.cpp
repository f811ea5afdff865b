// Extended XYZ configuration files (worker/io/xyz.h).
#include <catch2/catch.hpp>

#include <sstream>

#include "worker/bench/disordered_packing.h"
#include "worker/io/xyz.h"

using namespace rheo;
using rheo::io::read_xyz;
using rheo::io::XyzError;

namespace {
Configuration read_text(const std::string& text) {
  std::istringstream in(text);
  return read_xyz(in, "t.xyz");
}
}  // namespace

TEST_CASE("write then read gives the same configuration, bit for bit") {
  auto c = bench::disordered_packing(50, 0.8, 4, 12.345);
  std::ostringstream out;
  io::write_xyz(out, c);
  const auto r = read_text(out.str());
  CHECK(r.L == c.L);
  CHECK(r.strain == c.strain);
  CHECK(r.rate == c.rate);
  CHECK(r.x == c.x);
  CHECK(r.y == c.y);
  CHECK(r.radius == c.radius);
  CHECK(r.ux == c.ux);
  CHECK(r.uy == c.uy);
  CHECK(r.omega == c.omega);
  // The header names the columns as OVITO and ASE expect.
  CHECK(out.str().find("Properties=species:S:1:pos:R:3:radius:R:1:velo:R:3:omega:R:1") != std::string::npos);
  CHECK(out.str().find("pbc=\"T T F\"") != std::string::npos);
}

TEST_CASE("the reader follows the column order of Properties, 2- or 3-component pos") {
  const auto a = read_text(
      "2\n"
      "Lattice=\"10 0 0 0 10 0 0 0 1\" Properties=species:S:1:pos:R:3:radius:R:1 pbc=\"T T F\" strain=0.5\n"
      "A 1 2 0 0.5\n"
      "B 3 4 0 0.7\n");
  const auto b = read_text(
      "2\n"
      "Properties=radius:R:1:omega:R:1:pos:R:2:id:I:1 Lattice=\"10 0 0 0 10 0 0 0 1\" strain=0.5\n"
      "0.5 0.25 1 2 7\n"
      "0.7 -0.25 3 4 8\n");
  CHECK(a.L == 10.0);
  CHECK(a.strain == 0.5);
  CHECK(b.x == a.x);
  CHECK(b.y == a.y);
  CHECK(b.radius == std::vector<double>{0.5, 0.7});
  CHECK(b.omega == std::vector<double>{0.25, -0.25});
  CHECK(a.omega.empty());
  CHECK(a.ux.empty());
}

TEST_CASE("positions outside the box are wrapped with the Lees-Edwards offset") {
  // strain 0.25 in a box of 8: offset 2. A particle at y = 9 is the image of
  // one at y = 1 shifted by +2 in x, so x = 3 maps to 1.
  const auto c = read_text(
      "1\nLattice=\"8 0 0 0 8 0 0 0 1\" Properties=pos:R:2:radius:R:1 strain=0.25\n3 9 0.5\n");
  CHECK(c.x[0] == Approx(1.0));
  CHECK(c.y[0] == Approx(1.0));
}

TEST_CASE("lab-frame velocities lose the affine flow") {
  const auto c = read_text(
      "1\nLattice=\"8 0 0 0 8 0 0 0 1\" Properties=pos:R:2:radius:R:1:velo:R:2 rate=0.01 "
      "velocity_frame=lab\n1 4 0.5 0.05 0.002\n");
  CHECK(c.ux[0] == Approx(0.05 - 0.01 * 4));
  CHECK(c.uy[0] == Approx(0.002));
}

TEST_CASE("a file that does not fit is refused with the line and the reason") {
  const std::string head = "Lattice=\"10 0 0 0 10 0 0 0 1\" Properties=species:S:1:pos:R:3:radius:R:1\n";
  CHECK_THROWS_WITH(read_text("two\n" + head), Catch::StartsWith("t.xyz:1: expected the particle count"));
  CHECK_THROWS_WITH(read_text("1\nProperties=pos:R:3:radius:R:1\nA 1 2 0 0.5\n"),
                    Catch::StartsWith("t.xyz:2: no Lattice="));
  CHECK_THROWS_WITH(read_text("1\nLattice=\"10 0 0 0 12 0 0 0 1\" Properties=pos:R:3:radius:R:1\n1 2 0 0.5\n"),
                    Catch::StartsWith("t.xyz:2: Lattice must be a square box"));
  CHECK_THROWS_WITH(read_text("1\nLattice=\"10 0 0 0 10 0 0 0 1\" Properties=pos:R:3\n1 2 0\n"),
                    Catch::StartsWith("t.xyz:2: Properties has no radius column"));
  CHECK_THROWS_WITH(read_text("1\nLattice=\"10 0 0 0 10 0 0 0 1\" Properties=pos:R:4:radius:R:1\n1 2 0 0 1\n"),
                    Catch::StartsWith("t.xyz:2: pos must have 2 or 3 components"));
  CHECK_THROWS_WITH(read_text("1\nLattice=\"10 0 0 0 10 0 0 0 1\" Properties=pos:R:3:radius:R:1 pbc=\"T F F\"\n1 2 0 1\n"),
                    Catch::StartsWith("t.xyz:2: pbc must be periodic in x and y"));
  CHECK_THROWS_WITH(read_text("3\n" + head + "A 1 2 0 0.5\nA 1 2 0\n"),
                    Catch::StartsWith("t.xyz:4: expected 5 columns (Properties), got 4"));
  CHECK_THROWS_WITH(read_text("2\n" + head + "A 1 2 0 0.5\nA 1 y 0 0.5\n"),
                    Catch::StartsWith("t.xyz:4: column 3 (pos): not a number 'y'"));
  CHECK_THROWS_WITH(read_text("3\n" + head + "A 1 2 0 0.5\nA 1 2 0 0.5\n"),
                    Catch::StartsWith("t.xyz:5: file ends after 2 of 3 particle lines"));
  CHECK_THROWS_WITH(read_text("1\n" + head + "A 1 2 0 -0.5\n"),
                    Catch::StartsWith("t.xyz:3: radius must be > 0"));
  CHECK_THROWS_WITH(read_text("1\n" + head + "A 1 2 0 0.5\nA 1 2 0 0.5\n"),
                    Catch::StartsWith("t.xyz:4: more lines than the 1 particles"));
  CHECK_THROWS_AS(io::read_xyz_file("/nonexistent/c.xyz"), XyzError);
}
