// The cell fields sdeu writes to CGNS, under the SIDS data-name conventions
// (SIDS Annex A: Density, MomentumX/Y/Z, EnergyStagnationDensity, Pressure,
// Mach, CoefPressure), in sdeu's nondimensional variables (gas.hpp: ρ∞ = 1,
// a∞ = 1; c_p = (p − p∞)/q∞).
//
// The first harmonic of c_p is the linearization of the same pressure<D>
// function the scheme uses, taken by forward-mode AD along Re q̃ and Im q̃
// (two directions), so no hand-written derivative of p(q) exists to drift.
#pragma once

#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/cgns.hpp"
#include "physics/gas.hpp"

namespace sdeu {

template <int D> const char *conservative_name(int m) {
  static const char *names3[5] = {"Density", "MomentumX", "MomentumY", "MomentumZ", "EnergyStagnationDensity"};
  static const char *names2[4] = {"Density", "MomentumX", "MomentumY", "EnergyStagnationDensity"};
  return D == 3 ? names3[m] : names2[m];
}

// Mean flow: conservative variables, pressure, Mach number, c_p per cell.
// q: D + 2 values per cell; q_dyn: the dynamic pressure c_p is taken with.
template <int D>
CgnsSolution mean_flow_solution(const std::string &name, const std::vector<double> &q, const Gas &gas, double p_inf,
                                double q_dyn) {
  constexpr int NV = D + 2;
  const std::size_t cells = q.size() / NV;
  CgnsSolution s;
  s.name = name;
  for (int m = 0; m < NV; ++m) s.fields.push_back({conservative_name<D>(m), 1, {}});
  s.fields.push_back({"Pressure", 1, {}});
  s.fields.push_back({"Mach", 1, {}});
  s.fields.push_back({"CoefPressure", 1, {}});
  for (auto &f : s.fields) f.values.reserve(cells);
  for (std::size_t c = 0; c < cells; ++c) {
    State<double, D> qc;
    for (int m = 0; m < NV; ++m) s.fields[m].values.push_back(qc[m] = q[NV * c + m]);
    const Primitive<double, D> w = to_primitive<D>(qc, gas);
    double u2 = 0.0;
    for (int d = 0; d < D; ++d) u2 += w.u[d] * w.u[d];
    s.fields[NV].values.push_back(w.p);
    s.fields[NV + 1].values.push_back(std::sqrt(u2) / sound_speed<D>(w, gas));
    s.fields[NV + 2].values.push_back((w.p - p_inf) / q_dyn);
  }
  return s;
}

// First harmonic q̃ (complex, per unit mode amplitude) about the mean qbar:
// two solutions, stem + "_Re" and stem + "_Im", with the conservative
// variables and CoefPressure = p̃/q∞, p̃ = (∂p/∂q)(qbar) q̃.
template <int D>
std::vector<CgnsSolution> perturbation_solutions(const std::string &stem, const std::vector<std::complex<double>> &dq,
                                                 const std::vector<double> &qbar, const Gas &gas, double q_dyn) {
  constexpr int NV = D + 2;
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 2, 1>>;
  const std::size_t cells = qbar.size() / NV;
  if (dq.size() != qbar.size())
    throw std::runtime_error("perturbation '" + stem + "': " + std::to_string(dq.size()) + " values for " +
                             std::to_string(qbar.size()) + " of the mean flow");
  std::vector<CgnsSolution> out(2);
  out[0].name = stem + "_Re";
  out[1].name = stem + "_Im";
  for (int part = 0; part < 2; ++part) {
    for (int m = 0; m < NV; ++m) out[part].fields.push_back({conservative_name<D>(m), 1, {}});
    out[part].fields.push_back({"CoefPressure", 1, {}});
  }
  for (std::size_t c = 0; c < cells; ++c) {
    State<AD, D> qc;
    for (int m = 0; m < NV; ++m) {
      const std::complex<double> z = dq[NV * c + m];
      qc[m] = AD(qbar[NV * c + m], Eigen::Matrix<double, 2, 1>(z.real(), z.imag()));
      out[0].fields[m].values.push_back(z.real());
      out[1].fields[m].values.push_back(z.imag());
    }
    const AD p = pressure<D>(qc, gas);
    out[0].fields[NV].values.push_back(p.derivatives()[0] / q_dyn);
    out[1].fields[NV].values.push_back(p.derivatives()[1] / q_dyn);
  }
  return out;
}

} // namespace sdeu
