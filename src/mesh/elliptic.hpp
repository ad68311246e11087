// Elliptic smoothing of a 2D structured block (nk == 0): the Thompson–Thames–
// Mastin equations (Thompson, Warsi & Mastin, "Numerical Grid Generation",
// 1985, ch. 6)
//     α x_ξξ − 2β x_ξη + γ x_ηη = −J²(P x_ξ + Q x_η)   (and the same for y),
//     α = x_η² + y_η², β = x_ξx_η + y_ξy_η, γ = x_ξ² + y_ξ², J = x_ξy_η − x_ηy_ξ,
// with ξ = i, η = j, central differences, all boundary nodes held fixed.
// The controls are stored in the Thomas–Middlecoff scaling φ = J²P/α,
// ψ = J²Q/γ, i.e. α(x_ξξ + φx_ξ) − 2βx_ξη + γ(x_ηη + ψx_η) = 0: the same
// equations, but dimensionless controls; |φ|, |ψ| ≤ control_limit = 2 keeps
// every line system diagonally dominant.
//
// Controls, φ = φ_bg + Δφ(i)e^{−aj}, ψ = ψ_bg + Δψ(i)e^{−bj}:
//  * background φ_bg, ψ_bg (background_control): those for which the initial
//    (algebraic) grid solves the discrete equations exactly, limited to
//    ±background_limit about the 1D spacing-ratio values −2(d₊−d₋)/(d₊+d₋)
//    and then smoothed by background_smoothing (1,2,1) filter passes. The
//    grid keeps the algebraic grid's point distribution, including the
//    stretching near a curved wall that a plain Laplace/TTM solution would
//    destroy, while its kinks are smoothed out. (Without it, the decaying
//    wall control alone must hold a 1.27-ratio wall clustering across the
//    whole field and the iteration was found to diverge.)
//  * wall corrections Δφ, Δψ (orthogonality_control): Steger & Sorenson
//    (1979, J. Comput. Phys. 33) / Sorenson's GRAPE (NASA TM-81198, 1980):
//    with the wanted wall derivative r_η = T (along the wall normal n, the
//    tangent r_ξ turned +90° unless wall_normal_x/y are given), r_ξη from T
//    along the wall and r_ηη from the current grid by Sorenson's one-sided
//    formula (−7r₀ + 8r₁ − r₂)/2 − 3T, the equations at j = 0 are solved for
//    φ, ψ; the difference to the background is under-relaxed
//    (control_relaxation) and decays into the field with e^{−aj}, e^{−bj}.
//    Sorenson's fixed point does not by itself give the wanted first cell, so
//    T is corrected each iteration by the first-cell error S n − (r₁ − r₀)
//    (gain wall_feedback; in the spirit of Hilgenstock 1988): at convergence
//    the first cell has height S along n and is orthogonal to the wall.
//    wall_control_weight fades the correction out (e.g. along a far wake
//    cut, where cells of aspect ratio ~100 make φ ill-conditioned).
//
// Solver: alternating successive line over-relaxation, j-lines (implicit
// across the strong wall clustering) then i-lines, Thomas algorithm, metric
// coefficients lagged; stops when the largest node move of one iteration,
// relative to the local j spacing, is below tolerance.
#pragma once

#include <vector>

#include "mesh/grid.hpp"

namespace sdeu {

struct EllipticOptions {
  int max_iterations = 300;
  double tolerance = 1e-5;        // max node move per iteration / local j spacing
  double wall_spacing = 0.004;    // first-cell height S at j = 0
  std::vector<double> wall_spacing_per_node; // optional, ni+1 values: S per j = 0 node
  std::vector<double> wall_normal_x, wall_normal_y; // optional, ni+1 values: wanted
                                  // directions of the j lines at j = 0 (default: r_ξ turned +90°)
  std::vector<double> wall_control_weight; // optional, ni+1 values in [0,1] scaling Δφ, Δψ
  bool orthogonality_control = true; // wall control on (false: background control only)
  bool background_control = true;    // φ_bg, ψ_bg from the initial grid (false: 0)
  double background_limit = 1.0;     // max deviation of those from their 1D values
  int background_smoothing = 20;     // (1,2,1) filter passes over them
  double decay_a = 0.5, decay_b = 0.5; // Δφ ∝ e^{−a j}, Δψ ∝ e^{−b j}
  double relaxation = 1.0;         // SLOR factor ω, in (0,2)
  double control_relaxation = 0.05; // under-relaxation of the wall corrections
  double control_limit = 2.0;      // bound on |φ|, |ψ| (diagonal dominance), ≤ 2
  double wall_feedback = 0.3;      // gain of the first-cell correction of T, 0: off
};

struct EllipticResult {
  Block block;
  int iterations = 0;
  double final_change = 0.0; // last iteration's max node move / local j spacing
};

// Smooths the interior nodes of a 2D block; the boundary nodes (i = 0, ni,
// j = 0, nj) are copied bit-identically. Throws std::runtime_error naming the
// bad value on a 3D or too small block, bad options, an initial grid with a
// non-positive Jacobian, or a diverging iteration.
EllipticResult elliptic_smooth(const Block &initial, const EllipticOptions &options);

} // namespace sdeu
