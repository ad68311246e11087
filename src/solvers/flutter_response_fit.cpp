// The matrix pencil fit of flutter_response_fit.hpp.
#include "solvers/flutter_response_fit.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

namespace sdeu {

double DampedMode::log_decrement() const { return frequency > 0.0 ? -2.0 * M_PI * growth / frequency : NAN; }

std::vector<DampedMode> fit_damped_modes(const std::vector<double> &y, double dt, int max_order, double sv_tol) {
  using C = std::complex<double>;
  const int N = int(y.size());
  if (N < 8) throw std::invalid_argument("fit_damped_modes: " + std::to_string(N) + " samples, at least 8 needed");
  // pencil parameter L between N/3 and N/2 (Hua & Sarkar's best noise behaviour)
  const int L = N / 2, rows = N - L;
  Eigen::MatrixXd Y(rows, L + 1);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j <= L; ++j) Y(i, j) = y[i + j];
  Eigen::BDCSVD<Eigen::MatrixXd> svd(Y, Eigen::ComputeThinV);
  const Eigen::VectorXd &s = svd.singularValues();
  int M = 0;
  while (M < std::min<int>(max_order, int(s.size())) && s(M) > sv_tol * s(0)) ++M;
  if (M == 0) return {};
  const Eigen::MatrixXd V = svd.matrixV().leftCols(M);
  const Eigen::MatrixXd V1 = V.topRows(L), V2 = V.bottomRows(L);
  // V₁ᵀ-pencil: Y₁⁺Y₂ has the poles z_i; in the signal subspace it is V₁⁺V₂
  const Eigen::MatrixXd P = V1.completeOrthogonalDecomposition().solve(V2);
  const Eigen::VectorXcd z = P.eigenvalues();
  // amplitudes: y_k = Σ c_i z_i^k in the least-squares sense
  Eigen::MatrixXcd Z(N, M);
  for (int i = 0; i < M; ++i) {
    C p = 1.0;
    for (int k = 0; k < N; ++k) Z(k, i) = p, p *= z(i);
  }
  Eigen::VectorXcd yc(N);
  for (int k = 0; k < N; ++k) yc(k) = y[k];
  const Eigen::VectorXcd c = Z.colPivHouseholderQr().solve(yc);
  std::vector<DampedMode> modes;
  for (int i = 0; i < M; ++i) {
    const C lam = std::log(z(i)) / dt;
    if (lam.imag() < 0.0) continue; // the conjugate of a pair
    const bool pair = lam.imag() > 0.0;
    DampedMode m;
    m.growth = lam.real();
    m.frequency = lam.imag();
    m.amplitude = (pair ? 2.0 : 1.0) * std::abs(c(i));
    m.end_amplitude = m.amplitude * std::exp(m.growth * dt * (N - 1));
    modes.push_back(m);
  }
  std::sort(modes.begin(), modes.end(),
            [](const DampedMode &a, const DampedMode &b) { return a.end_amplitude > b.end_amplitude; });
  return modes;
}

} // namespace sdeu
