// Airfoil surface geometry for the grid generators: a closed, dense point list
// and a cubic-spline representation of it.
//
// Point order (the one the C-grid index i follows): trailing edge → lower
// surface → leading edge → upper surface → trailing edge, i.e. clockwise
// around the body; with the grid index j pointing away from the surface this
// makes every C-grid cell counter-clockwise. The first and the last point are
// bit-identical (the trailing-edge closure point). A blunt trailing edge is
// closed by a straight base: the list then starts and ends at the base
// midpoint, runs down the lower half of the base, around the airfoil and back
// down the upper half; the two base corners are spline breaks.
//
// Parametrisation: s ∈ [0,1] is the cumulative chord length (sum of point-to-
// point distances) normalised by its total; for the dense lists made here it
// equals the normalised arc length to O(h²). Each smooth run between breaks
// is interpolated by a not-a-knot cubic spline in x(s), y(s) (Press et al.,
// Numerical Recipes §3.3, with de Boor's not-a-knot end condition: it keeps
// the O(h⁴) accuracy up to the ends, where a natural spline's forced zero
// curvature would give O(h²) errors at the sharp trailing edge).
//
// Shapes (make_airfoil):
//  * "nacaMPTT" (M, P, TT digits): NACA 4-digit section (Abbott & von
//    Doenhoff 1959, §6.4), thickness y_t = 5t(0.2969√x − 0.1260x − 0.3516x²
//    + 0.2843x³ − 0.1015x⁴) laid off normal to the camber line. Sharp trailing
//    edge (default): the formula is continued past x = 1 to its root
//    x_c = 1.0089304 (the root does not depend on t), as Vassberg & Jameson
//    (2010, "In pursuit of grid convergence for two-dimensional Euler
//    solutions", J. Aircraft 47(4)) do for the NACA 0012. x is kept as the
//    formula gives it: the nominal chord is 1 (LE at x = 0) and the sharp
//    trailing edge lies at x = x_c, so forces normalised by chord 1 compare
//    with the literature for this closed shape. Blunt (sharp = false): the
//    original section on x ∈ [0,1] with a straight base. 801 points,
//    cosine-clustered (x = x_c(1 − cos β)/2, β uniform) at both LE and TE:
//    the spline then reproduces the formula to better than 1e-6 chords.
//  * "naca64a010": ordinates (percent chord) read from data_dir/naca64a010.dat,
//    interpolated by a not-a-knot spline of y in u = √x (smooth through the
//    round nose, where y ∝ √x) and resampled as above. The tabulated trailing
//    edge is blunt (0.021 %c half thickness). Default: closed to a sharp point
//    at x = 1 by subtracting the linear ramp x·y_te from the half thickness
//    (a change below 2.1e-4 c that keeps the nose and the 1 chord length,
//    unlike a continuation past x = 1, for which tabulated data give no
//    formula); sharp = false keeps it blunt with a straight base.
//  * anything else: path to a Selig-format file (a name line, then "x y"
//    lines from the TE over the upper surface to the LE and back along the
//    lower surface to the TE; the opposite direction is detected from the
//    polygon's signed area and accepted). Coordinates are used as given (no
//    re-normalisation); consecutive duplicate points are dropped. A blunt
//    trailing edge is closed as for the 64A010 (ramp of the offset from the
//    base midpoint over each surface, from zero at the LE) unless
//    sharp = false.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace sdeu {

// Interpolating cubic spline v(t) through (t_k, v_k), t strictly increasing.
// Two knots: the straight line; three knots with not-a-knot: the parabola.
class CubicSpline {
public:
  enum class End { Natural, NotAKnot };
  CubicSpline() = default;
  CubicSpline(std::vector<double> t, std::vector<double> v, End end = End::NotAKnot);
  double value(double t) const;      // t outside [t_0, t_n] is clamped
  double derivative(double t) const; // dv/dt
  double t_begin() const { return t_.front(); }
  double t_end() const { return t_.back(); }

private:
  std::size_t interval(double t) const;
  std::vector<double> t_, v_, m_; // knots, values, second derivatives
};

struct AirfoilGeometry {
  std::string name;
  std::vector<double> x, y; // closed point list (order above), front() == back()
  std::vector<double> s;    // normalised cumulative chord length of each point
  std::vector<int> breaks;  // indices of spline breaks, incl. 0 and size()-1
  std::vector<CubicSpline> spline_x, spline_y; // one per run between breaks
  double length = 0.0;      // total chord length of the point list (≈ perimeter)
  double s_le = 0.5;        // parameter of the leading-edge point
  double te_x = 1.0, te_y = 0.0; // trailing-edge closure point (first/last point)
  bool sharp_te = true;

  std::array<double, 2> point(double s) const;   // s clamped to [0,1]
  std::array<double, 2> tangent(double s) const; // d(x,y)/ds (not unit)
  std::size_t size() const { return x.size(); }
};

// Spline geometry from a closed point list in the order above (front() is
// made bit-identical to back() if they differ by < 1e-12 chords, otherwise a
// std::runtime_error is thrown). breaks: interior spline breaks (corners);
// le_index: index of the leading-edge point, −1 = the point of smallest x.
AirfoilGeometry airfoil_from_points(std::string name, std::vector<double> x, std::vector<double> y,
                                    std::vector<int> breaks = {}, int le_index = -1);

AirfoilGeometry make_airfoil(const std::string &spec, bool sharp_trailing_edge = true,
                             const std::string &data_dir = "data");

// NACA 4-digit thickness function without the 5t factor:
// y_t / (5t) = 0.2969√x − 0.1260x − 0.3516x² + 0.2843x³ − 0.1015x⁴.
double naca4_thickness_shape(double x);
// Root x > 1 of naca4_thickness_shape (sharp-TE closure), 1.0089304...
double naca4_closure_x();

} // namespace sdeu
