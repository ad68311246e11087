// Scalar-type helpers for kernels written once and instantiated for several
// number types: double (residual), Eigen::AutoDiffScalar (Jacobian blocks and
// grid-motion sensitivities by forward-mode AD), std::complex<double>
// (complex-step checks). Kernels branch on value(x) only, never on x itself,
// so every instantiation takes the same branch and derivatives are those of
// the branch taken.
#pragma once

#include <cmath>
#include <complex>
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

namespace sdeu {

inline double value(double x) { return x; }
inline double value(const std::complex<double> &x) { return x.real(); }
template <class D> double value(const Eigen::AutoDiffScalar<D> &x) { return value(x.value()); }

// |x| for any scalar: the derivative is sign(x) (0 at exactly 0 is never
// needed: kernels smooth |x| where it matters, Eq. 15).
template <class T> T abs_value(const T &x) { return value(x) < 0.0 ? T(-x) : x; }

template <class T> T square(const T &x) { return x * x; }

// Scalar type of a state vector: Eigen-free fixed-size array so that kernels
// work for any T with the arithmetic operators.
template <class T, int N> struct StaticVector {
  T v[N];
  T &operator[](int i) { return v[i]; }
  const T &operator[](int i) const { return v[i]; }
};

} // namespace sdeu
