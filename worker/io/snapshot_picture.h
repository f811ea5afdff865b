#pragma once
// Pictures of one configuration like the paper's Figs. 10-11 (Maiti et al.):
// disks coloured by rotation (diverging map of delta omega = omega - <omega>:
// clockwise red, anticlockwise blue, small rotation grey), contacts as lines
// between centres (sliding contacts orange, sticking ones dark grey), and the
// non-affine (peculiar) velocities as arrows. y points up.
// PNG is drawn with cairo; SVG is written directly as <circle>, <line> and
// arrow elements, so that the file stays editable (cairo's SVG surface turns
// circles into Bezier paths).

#include <string>

#include "worker/geometry/configuration.h"

namespace rheo::io {

struct PictureOptions {
  int width_px = 1200;        // PNG side (the SVG uses the same coordinates)
  bool contacts = true;
  bool arrows = true;
  double omega_scale = 0.0;   // |delta omega| at full colour; 0: 2 standard deviations
  double arrow_length = 1.5;  // arrow length (small diameters) of the 95th percentile |u|
};

// Throw std::runtime_error naming the path on failure.
void write_png(const std::string& path, const Configuration& c, const PictureOptions& o = {});
void write_svg(const std::string& path, const Configuration& c, const PictureOptions& o = {});

}  // namespace rheo::io
