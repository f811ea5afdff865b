#pragma once
// The engine's particle state as a structure of arrays (one contiguous array
// per quantity, so the force and integration loops stream through memory).
// Velocities are peculiar: u_i = v_i - gdot * y_i * x_hat (docs/model.md
// "Boundary conditions"). The Lees-Edwards strain is accumulated; the offset
// s = frac(strain) * L is derived from it on demand and never accumulated.

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace rheo::engine {

constexpr double kPi = 3.14159265358979323846;
// docs/model.md "System": half the disks have diameter 1, half diameter 1.4.
constexpr double kRadiusSmall = 0.5;
constexpr double kRadiusLarge = 0.7;

struct State {
  double L = 0.0;           // square box side
  double strain = 0.0;      // accumulated, not reduced mod 1
  double rate = 0.0;        // imposed shear rate gdot
  double time = 0.0;
  std::int64_t step = 0;

  // Per particle, in the current (spatially sorted) order.
  std::vector<double> x, y;         // positions in [0, L)
  std::vector<double> ux, uy;       // peculiar velocities
  std::vector<double> omega;        // spins
  std::vector<double> fx, fy, torque;  // total force (contact + drag + shear term) and torque
  std::vector<double> radius, mass, inv_mass, inv_inertia;  // derived from radius only
  std::vector<std::int32_t> id;     // original particle index (0 .. n-1)

  int size() const { return static_cast<int>(x.size()); }

  // Lees-Edwards offset of the image above the box, in [0, L).
  double offset() const { return (strain - std::floor(strain)) * L; }

  // Peculiar translational plus rotational kinetic energy of particle i.
  double kinetic_energy(int i) const {
    return 0.5 * mass[i] * (ux[i] * ux[i] + uy[i] * uy[i]) + 0.5 / inv_inertia[i] * omega[i] * omega[i];
  }

  void resize(int n) {
    for (auto* v : {&x, &y, &ux, &uy, &omega, &fx, &fy, &torque, &radius, &mass, &inv_mass, &inv_inertia})
      v->assign(static_cast<std::size_t>(n), 0.0);
    id.assign(static_cast<std::size_t>(n), 0);
  }

  // Areal density 1: m = pi R^2, I = m R^2 / 2 (docs/model.md "System"). Always
  // derived the same way, so a restored state gets the same bits.
  void set_radius(int i, double R) {
    radius[i] = R;
    mass[i] = kPi * R * R;
    inv_mass[i] = 1.0 / mass[i];
    inv_inertia[i] = 1.0 / (0.5 * mass[i] * R * R);
  }

  // All arrays indexed per particle, for reordering (a fixed array: no
  // allocation in the step).
  std::array<std::vector<double>*, 12> double_arrays() {
    return {&x, &y, &ux, &uy, &omega, &fx, &fy, &torque, &radius, &mass, &inv_mass, &inv_inertia};
  }
};

}  // namespace rheo::engine
