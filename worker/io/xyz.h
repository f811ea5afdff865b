#pragma once
// Extended XYZ configuration files, as ASE and OVITO read and write them
// (docs/analysis.md "Configuration files"):
//   line 1: particle count N
//   line 2: Lattice="L 0 0 0 L 0 0 0 Lz" Properties=species:S:1:pos:R:3:radius:R:1
//           [:velo:R:3][:omega:R:1] pbc="T T F" strain=<accumulated> [rate=<gdot>]
//   N lines: one particle each, columns as Properties says.
// The reader follows whatever column order Properties gives, takes pos (or
// positions) with 2 or 3 components (z ignored), radius (or radii), optional
// velo (vel, velocities; 2 or 3 components) and omega (spin; 1 component, or
// 3 taking z), and skips other columns. Velocities are peculiar (the affine
// flow gdot*y removed) unless line 2 says velocity_frame=lab, in which case
// rate= must be given and the flow is subtracted. Positions are wrapped into
// the box with the Lees-Edwards offset. A file that does not fit is refused
// with "PATH:LINE: reason".

#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>

#include "worker/geometry/configuration.h"

namespace rheo::io {

struct XyzError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// `name` is used in error messages (the path, or "<stdin>").
Configuration read_xyz(std::istream& in, const std::string& name);
Configuration read_xyz_file(const std::string& path);

// Writes species (A: small, B: large), pos (3 components, z = 0), radius,
// and velo/omega when present; numbers with 17 significant digits so a
// written file reads back to the same bits. Contacts are not part of XYZ
// (see write_contacts).
void write_xyz(std::ostream& out, const Configuration& c);
void write_xyz_file(const std::string& path, const Configuration& c);

// Contact list beside the XYZ: a header line, then "i j fn ft sliding".
void write_contacts(std::ostream& out, const Configuration& c);

}  // namespace rheo::io
