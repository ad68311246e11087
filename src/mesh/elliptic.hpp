// Elliptic smoothing of a 2D structured block (nk == 0): the Thompson–Thames–
// Mastin equations (Thompson, Warsi & Mastin, "Numerical Grid Generation",
// 1985, ch. 6)
//     α x_ξξ − 2β x_ξη + γ x_ηη = −J²(P x_ξ + Q x_η)   (and the same for y),
//     α = x_η² + y_η², β = x_ξx_η + y_ξy_η, γ = x_ξ² + y_ξ², J = x_ξy_η − x_ηy_ξ,
// with ξ = i, η = j, central differences, all boundary nodes held fixed.
//
// Control functions (Steger & Sorenson 1979, J. Comput. Phys. 33; Sorenson's
// GRAPE, NASA TM-81198, 1980) act at the j = 0 line: the wanted wall
// derivative r_η = T_i is the unit normal (the tangent r_ξ turned +90°, which
// keeps J > 0 for counter-clockwise cells) times the spacing; r_ξη follows
// from T along the wall, r_ηη from the current grid by Sorenson's one-sided
// formula r_ηη = (−7r₀ + 8r₁ − r₂)/2 − 3T, and the TTM equations at the wall
// are solved for P and Q. These wall values are under-relaxed from iteration
// to iteration and decay into the field as p(ξ)e^{−aη}, q(ξ)e^{−bη}.
// They are stored in the Thomas–Middlecoff scaling φ = J²P/α, ψ = J²Q/γ, i.e.
//     α(x_ξξ + φ x_ξ) − 2β x_ξη + γ(x_ηη + ψ x_η) = 0,
// which is the same equation but makes the controls dimensionless: |φ|,|ψ| ≤ 2
// (control_limit) keeps the central-difference line systems diagonally
// dominant, and the decay e^{−aη} acts on the effective source whatever the
// stretching (with P itself, J²/γ ∝ |r_η|² grows like r^{2j} on a geometric
// grid of ratio r and can undo the decay).
//
// First-cell height: the TTM/GRAPE control sets the wall derivative, not the
// first cell; the target |T| is S·(11 − 7r + 2r²)/6, the derivative at j = 0
// of the cubic through the first four nodes of a geometric distribution of
// ratio r (r from the initial grid) whose first cell is S, and it is
// corrected each iteration by the ratio of S to the actual first-cell height
// (a feedback in the spirit of Hilgenstock 1988), so the converged grid has
// first cells of height S along the wall normal.
//
// Solver: alternating successive line over-relaxation, j-lines (implicit
// across the strong wall clustering) then i-lines, Thomas algorithm, metric
// coefficients lagged; stops when the largest node move in one iteration,
// relative to the local j spacing, is below tolerance.
#pragma once

#include <vector>

#include "mesh/grid.hpp"

namespace sdeu {

struct EllipticOptions {
  int max_iterations = 300;
  double tolerance = 1e-5;       // max node move per iteration / local j spacing
  double wall_spacing = 0.004;   // first-cell height S at j = 0
  std::vector<double> wall_spacing_per_node; // optional, ni+1 values: S per j = 0 node
  std::vector<double> wall_normal_x, wall_normal_y; // optional, ni+1 values: wanted unit
                                 // directions of the j lines at j = 0 (default: r_ξ turned +90°)
  std::vector<double> wall_control_weight; // optional, ni+1 values in [0,1]: scales the wall
                                 // control per j = 0 node (0: background control only)
  bool orthogonality_control = true; // Steger–Sorenson wall control on/off
  bool background_control = true;    // φ, ψ from the initial grid (see above)
  double background_limit = 1.0;     // max deviation of those from their 1D (spacing-ratio) values
  int background_smoothing = 20;     // (1,2,1) filter passes on them: what smooths the grid
  double decay_a = 0.5, decay_b = 0.5; // P ∝ e^{−a j}, Q ∝ e^{−b j}
  double relaxation = 1.0;       // SLOR factor ω
  double control_relaxation = 0.05; // under-relaxation of the wall P, Q updates
  double control_limit = 2.0;    // |φ|, |ψ| bound (diagonal dominance)
  double wall_feedback = 0.3;    // gain of the first-cell correction of the target r_η, 0: off
};

struct EllipticResult {
  Block block;
  int iterations = 0;
  double final_change = 0.0; // last iteration's max node move / local j spacing
};

// Smooths the interior nodes of a 2D block; all boundary nodes (i = 0, ni,
// j = 0, nj) are kept bit-identical. Throws std::runtime_error on a 3D or
// too small block, bad option values, or a non-finite iterate.
EllipticResult elliptic_smooth(const Block &initial, const EllipticOptions &options);

} // namespace sdeu
