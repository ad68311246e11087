// Perfect gas, Eq. 3 of Kreiselmaier & Laschka (2000): p = (γ−1)[e − ½ρ|u|²].
//
// Nondimensionalisation used throughout sdeu: ρ∞ = 1, a∞ = 1 (so p∞ = 1/γ,
// |u∞| = M∞), lengths in chords, time in c/a∞. A reduced frequency
// k_red = ωc/U∞ is then ω = k_red·M∞ in code units.
//
// Conserved variables in D dimensions: q = (ρ, ρu_1..ρu_D, e), NV = D + 2.
#pragma once

#include "physics/scalar.hpp"

namespace sdeu {

template <int D> constexpr int nvar() { return D + 2; }
template <int D> constexpr int energy_index() { return D + 1; }
constexpr int kDensity = 0;
constexpr int kMomentum = 1; // first momentum component

template <class T, int D> using State = StaticVector<T, D + 2>;
template <class T, int D> using Vector = StaticVector<T, D>;

struct Gas {
  double gamma = 1.4;
};

template <class T, int D> struct Primitive {
  T rho;
  Vector<T, D> u;
  T p;
};

template <int D, class T> T kinetic_energy_density(const State<T, D> &q) {
  T m2 = T(0.0);
  for (int d = 0; d < D; ++d) m2 += q[kMomentum + d] * q[kMomentum + d];
  return 0.5 * m2 / q[kDensity];
}

template <int D, class T> T pressure(const State<T, D> &q, const Gas &gas) {
  return (gas.gamma - 1.0) * (q[energy_index<D>()] - kinetic_energy_density<D>(q));
}

template <int D, class T> Primitive<T, D> to_primitive(const State<T, D> &q, const Gas &gas) {
  Primitive<T, D> w;
  w.rho = q[kDensity];
  for (int d = 0; d < D; ++d) w.u[d] = q[kMomentum + d] / q[kDensity];
  w.p = pressure<D>(q, gas);
  return w;
}

template <int D, class T> State<T, D> to_conserved(const Primitive<T, D> &w, const Gas &gas) {
  State<T, D> q;
  q[kDensity] = w.rho;
  T u2 = T(0.0);
  for (int d = 0; d < D; ++d) {
    q[kMomentum + d] = w.rho * w.u[d];
    u2 += w.u[d] * w.u[d];
  }
  q[energy_index<D>()] = w.p / T(gas.gamma - 1.0) + T(0.5) * w.rho * u2;
  return q;
}

template <int D, class T> T sound_speed(const Primitive<T, D> &w, const Gas &gas) {
  using std::sqrt;
  return sqrt(gas.gamma * w.p / w.rho);
}

template <int D, class T, class Tb> T dot(const Vector<T, D> &a, const Vector<Tb, D> &b) {
  T s = a[0] * b[0];
  for (int d = 1; d < D; ++d) s += a[d] * b[d];
  return s;
}

// Axes: x along the chord (downstream); in 2D y is up; in 3D y is the span and
// z is up (the LANN wing convention). `up_axis<D>()` names the lift direction.
template <int D> constexpr int up_axis() { return D == 2 ? 1 : 2; }

// Free stream at Mach M, angle of attack α (rad) in the chord–up plane and
// sideslip β (rad, 3D only).
template <int D> State<double, D> free_stream_state(double mach, double alpha, double beta, const Gas &gas) {
  Primitive<double, D> w;
  w.rho = 1.0;
  w.p = 1.0 / gas.gamma;
  for (int d = 0; d < D; ++d) w.u[d] = 0.0;
  w.u[0] = mach * std::cos(alpha) * std::cos(beta);
  w.u[up_axis<D>()] = mach * std::sin(alpha) * std::cos(beta);
  if (D == 3) w.u[1] = mach * std::sin(beta);
  return to_conserved<D>(w, gas);
}

} // namespace sdeu
