// First harmonics of the section loads of a wing (physics/section_loads.hpp)
// from an lfd solution, by forward AD through the same integration:
//   c̃ = [∂c/∂c_p · Re c̃_p + ∂c/∂x · x̃ + ∂c/∂x_r · x̃_r] + i [∂c/∂c_p · Im c̃_p]
// x̃ the grid perturbation of the mode (the cut's material points move with
// the body), x̃_r the displacement of the body-fixed moment reference point.
// The wall geometry has no rate term: the grid velocity enters through c̃_p
// alone. Chord and α stay those of the mean section.
#pragma once

#include <complex>
#include <stdexcept>
#include <vector>

#include "jacobian/motion_sensitivity.hpp"
#include "physics/section_loads.hpp"

namespace sdeu {

// `cp`, `cp1` per wall face of the list the section was cut from; `dref`
// the (x, y, z) displacement of the moment reference point.
inline SectionLoads<std::complex<double>> section_load_harmonic(const WingSection &s, const std::vector<double> &X,
                                                                const std::vector<double> &dX, const double dref[3],
                                                                const std::vector<double> &cp,
                                                                const std::vector<std::complex<double>> &cp1,
                                                                double alpha, double moment_axis) {
  if (dX.size() != X.size() || cp1.size() != cp.size())
    throw std::runtime_error("section_load_harmonic: grid perturbation or c_p harmonic of another grid");
  const std::vector<Dual> Xre = make_dual(X, &dX), Xim = make_dual(X, nullptr);
  std::vector<Dual> cre(cp.size()), cim(cp.size());
  for (std::size_t k = 0; k < cp.size(); ++k) {
    cre[k] = Dual(cp[k], Eigen::Matrix<double, 1, 1>(cp1[k].real()));
    cim[k] = Dual(cp[k], Eigen::Matrix<double, 1, 1>(cp1[k].imag()));
  }
  const auto r = section_reference_point(s, moment_axis);
  const Dual ref_re[2] = {Dual(r[0], Eigen::Matrix<double, 1, 1>(dref[0])),
                          Dual(r[2], Eigen::Matrix<double, 1, 1>(dref[2]))};
  const Dual ref_im[2] = {Dual(r[0], Eigen::Matrix<double, 1, 1>(0.0)), Dual(r[2], Eigen::Matrix<double, 1, 1>(0.0))};
  const SectionLoads<Dual> Lr = section_loads<Dual>(s, Xre.data(), cre, alpha, ref_re);
  const SectionLoads<Dual> Li = section_loads<Dual>(s, Xim.data(), cim, alpha, ref_im);
  using C = std::complex<double>;
  return {C(tangent(Lr.cl), tangent(Li.cl)), C(tangent(Lr.cd), tangent(Li.cd)), C(tangent(Lr.cm), tangent(Li.cm))};
}

} // namespace sdeu
