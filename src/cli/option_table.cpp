#include "cli/option_table.hpp"

#include <algorithm>
#include <sstream>

namespace sdeu {

const std::vector<OptionInfo> &option_table() {
  static const std::vector<OptionInfo> table = {
      // case and output
      {"-output_dir", "DIR", "out/<case>", "directory for the results of this case", kCmdAll},
      {"-quiet", "", "false", "no progress lines", kCmdAll},
      {"-run_mpiexec", "\"LAUNCHER\"", "none", "run: the steady and lfd stages under this MPI launcher, e.g. \"mpirun -np 4\" (the report on one process)", kCmdRun},
      {"-mach", "M", "0.5", "free-stream Mach number (> 0)", kCmdFlow},
      {"-alpha", "DEG", "0", "mean angle of attack, degrees", kCmdFlow},
      {"-gamma", "G", "1.4", "ratio of specific heats", kCmdFlow},
      {"-moment_axis", "X/C", "0.25", "moment reference point: c_ref from the root leading edge", kCmdFlow},
      {"-ref_chord", "C", "root chord (2D: 1)", "reference chord c_ref of C_M and k_red, grid units", kCmdFlow},
      {"-ref_area", "S", "half-wing planform (2D: c_ref)", "reference area S_ref of the coefficients, grid units", kCmdFlow},
      // grid
      {"-grid_airfoil", "SPEC", "naca0012", "naca0012 | nacaMPTT | naca64a010 | parabolic:TAU | Selig file", kCmdAll},
      {"-grid_file", "FILE", "", "read a grid instead of generating one: CGNS (*.cgns) or Plot3D", kCmdAll},
      {"-grid_wing", "FILE", "", "planform file (y x_le z_le chord twist_deg section per line): C-H wing grid", kCmdAll},
      {"-grid_nk", "N", "40", "C-H grid: spanwise cells, root to spanwise far field", kCmdAll},
      {"-grid_nk_wing", "N", "28", "C-H grid: spanwise cells on the wing (the last one is the tip cap)", kCmdAll},
      {"-grid_span_farfield", "Y", "semispan + farfield", "C-H grid: y of the spanwise far field, root chords", kCmdAll},
      {"-grid_root_spacing", "H", "0.04", "C-H grid: spanwise cell size at the root, fraction of the semispan", kCmdAll},
      {"-grid_tip_spacing", "H", "0.01", "C-H grid: spanwise cell size at the tip (tip cap width), fraction of the semispan", kCmdAll},
      {"-grid_ni", "N", "180 (C) / 120 (H)", "cells along the C (wake + airfoil + wake), or per H block", kCmdAll},
      {"-grid_nj", "N", "30", "cells from the wall to the far field", kCmdAll},
      {"-grid_ni_wake", "N", "20", "C-grid: cells on each wake branch", kCmdAll},
      {"-grid_ni_airfoil", "N", "60", "H-grid: cells on each side of the airfoil", kCmdAll},
      {"-grid_farfield", "CHORDS", "20", "C-grid: distance of the far field (C-H grid: root chords from each local mid-chord)", kCmdAll},
      {"-grid_wall_spacing", "H", "0.004", "first cell height at the wall, chords", kCmdAll},
      {"-grid_le_spacing", "H", "0.004", "surface cell size at the leading edge, chords", kCmdAll},
      {"-grid_te_spacing", "H", "0.01", "surface cell size at the trailing edge, chords", kCmdAll},
      {"-grid_band", "X0,X1", "", "surface clustering band (e.g. the shock region), x/c", kCmdAll},
      {"-grid_band_spacing", "H", "0.01", "surface cell size in the band, chords", kCmdAll},
      {"-grid_blunt_te", "", "false", "NACA 4-digit: keep the blunt original trailing edge", kCmdAll},
      {"-grid_partition", "CUT", "natural (C-H wing grid: j on 2 ranks, jk on more)", "mpirun: how the cells are split over the ranks: natural (ranges of the natural order), i, j, k (slabs along that index), or two of them, e.g. jk (halves along j, each cut into slabs along k)", kCmdFlow},
      {"-grid_smoothing_iterations", "N", "400", "elliptic smoothing sweeps (0: algebraic grid)", kCmdAll},
      {"-grid_pitch", "DEG", "0", "rotate the whole grid nose-up (a rigid incidence change)", kCmdAll},
      {"-grid_cache", "", "true", "keep a generated grid in OUTPUT_DIR/grid.cache and read it back when its options match", kCmdAll},
      {"-grid_pitch_axis", "X/C", "0.25", "axis of -grid_pitch", kCmdAll},
      {"-grid_extrude", "DEPTH", "0", "extrude the 2D grid into one 3D cell layer of this depth", kCmdAll},
      // wing output (3D grids)
      {"-wing_stations", "ETA1,ETA2,...|none", "0.325,0.65 (3D)", "spanwise sections y/s for c_p and section loads (cli/wing_sections.hpp)", kCmdSteady | kCmdLfd | kCmdUnsteady | kCmdRun},
      {"-grid_extrude_nk", "N", "1", "-grid_extrude into N layers, symmetry planes at both ends", kCmdAll},
      // discretization
      {"-flux_entropy_fix", "DELTA1", "0.05", "Harten-Yee entropy correction delta_1 (Eq. 16)", kCmdFlow},
      {"-muscl_order", "1|2", "2", "1: first order; 2: MUSCL with van Albada", kCmdFlow},
      {"-muscl_limiter_k", "K", "1", "van Albada epsilon = (K h)^3 (0: the paper's limiter exactly)", kCmdFlow},
      {"-farfield_vortex", "", "false", "point-vortex correction of the far-field state", kCmdFlow},
      // steady
      {"-steady_max_it", "N", "150", "Newton iterations at most", kCmdSteady | kCmdRun},
      {"-steady_rtol", "R", "1e-12", "stop at residual norm ratio R", kCmdSteady | kCmdRun},
      {"-steady_atol", "A", "1e-15", "stop at residual norm A", kCmdSteady | kCmdRun},
      {"-steady_cfl_initial", "C", "10", "initial pseudo-time CFL", kCmdSteady | kCmdRun},
      {"-steady_freestream_cfl_initial", "C", "-steady_cfl_initial", "initial CFL of the grid whose solve starts from the free stream (the coarsest of the sequencing)", kCmdSteady | kCmdRun},
      {"-steady_cfl_max", "C", "1e12", "largest CFL of the continuation", kCmdSteady | kCmdRun},
      {"-steady_cfl_exponent", "E", "1.5", "CFL grows as (r0/r)^E (switched evolution relaxation)", kCmdSteady | kCmdRun},
      {"-steady_cfl_growth", "G", "2", "least CFL growth per full Newton step (recovers after damped steps)", kCmdSteady | kCmdRun},
      {"-steady_cfl_cut_floor", "F", "0.1", "a step the line search cut leaves at least F of the CFL", kCmdSteady | kCmdRun},
      {"-steady_cfl_fail_growth", "G", "1.25", "CFL growth per step near the CFL of the last cut (0: unlimited)", kCmdSteady | kCmdRun},
      {"-steady_merit_steady", "", "false", "line search on |R| instead of the pseudo-time step's residual", kCmdSteady | kCmdRun},
      {"-steady_jacobian", "exact|first_order|face_states", "first_order", "matrix the ILU preconditioner is built from (face_states: the first-order stencil of the exact matrix's Roe blocks, no second pass)", kCmdSteady | kCmdRun},
      {"-steady_monitor_detail", "", "false", "print per step what limited it (guards, line search, linear solve, limiter)", kCmdSteady | kCmdRun},
      {"-steady_limiter_smoothing", "S", "5", "continuation on a smoother limiter (K x S) when steps get cut (<= 1: off)", kCmdSteady | kCmdRun},
      {"-steady_smoothing_trigger", "N", "3", "line-search cut steps before the limiter continuation starts", kCmdSteady | kCmdRun},
      {"-steady_smoothing_rtol", "R", "1e-3", "residual ratio at which the smoothed limiter is released", kCmdSteady | kCmdRun},
      {"-steady_stall_window", "N", "60", "stop, reporting a stall, when |R| has not halved over N steps (0: never)", kCmdSteady | kCmdRun},
      {"-steady_grid_sequencing", "N", "3", "start on up to N coarser grids (every other node line, >= 1000 cells each)", kCmdSteady | kCmdRun},
      {"-steady_sequence_rtol", "R", "1e-3", "residual ratio the coarse grids are solved to", kCmdSteady | kCmdRun},
      {"-steady_sequence_max_it", "N", "150", "Newton steps on each coarse grid at most", kCmdSteady | kCmdRun},
      {"-steady_restart", "FILE", "", "start from a saved steady state", kCmdSteady | kCmdRun},
      {"-steady_write_vtk", "", "true", "write the mean flow as VTK", kCmdSteady | kCmdRun},
      {"-steady_write_cgns", "", "true", "write the mean flow as CGNS (steady.cgns)", kCmdSteady | kCmdRun},
      // frequency domain
      {"-lfd_k_red", "K1,K2,...", "0.1", "reduced frequencies omega c_ref / U", kCmdLfd | kCmdRun},
      {"-lfd_modes", "M1,M2,...", "pitch", "pitch, plunge, flap, or mode files (file:PATH)", kCmdLfd | kCmdRun},
      {"-pitch_axis", "X/C", "0.25", "spanwise pitch axis: c_ref from the root leading edge", kCmdLfd | kCmdUnsteady | kCmdRun},
      {"-flap_hinge", "X/C", "0.75", "trailing-edge flap hinge", kCmdLfd | kCmdUnsteady | kCmdRun},
      {"-lfd_deformation", "blend|rigid", "blend", "grid perturbation: smooth blending or rigid motion", kCmdLfd | kCmdUnsteady | kCmdRun},
      {"-lfd_limiter", "linearized|frozen", "linearized", "limiter perturbation: exact or frozen (paper)", kCmdLfd | kCmdRun},
      {"-lfd_reuse", "none|frequency|sweep", "sweep", "preconditioner reuse across frequencies", kCmdLfd | kCmdRun},
      {"-lfd_reuse_max_its", "N", "0", "rebuild a reused preconditioner past N iterations (0: break-even count)", kCmdLfd | kCmdRun},
      {"-lfd_rtol", "R", "1e-5", "linear solve tolerance (true residual; loads to about R relative)", kCmdLfd | kCmdRun},
      {"-lfd_guess_basis", "N", "10", "start each solve from the best combination of the last N solutions", kCmdLfd | kCmdRun},
      {"-lfd_stack_modes", "true|false", "false", "solve the modes of a frequency as one stacked system (sdeu's ILU)", kCmdLfd | kCmdRun},
      {"-lfd_ilu_relax", "W", "0", "relaxed modified ILU for sdeu's block ILU: W times the fill dropped from a row is added to its diagonal block (0: ILU(k), 1: modified ILU)", kCmdLfd | kCmdRun},
      {"-lfd_ilu_drop", "TAU", "0", "block dropping of the fill of sdeu's block ILU: a fill block of L or U below TAU times its row's diagonal block (Frobenius norms) is dropped, and the solves skip it (0: ILU(k) as is)", kCmdLfd | kCmdRun},
      {"-lfd_ilu_real_below", "K", "0", "below k_red K (and above 0) sdeu's block ILU factors the real J + omega V instead of J + i omega V: real 5x5 bfloat16 blocks, half the bytes, a quarter of the factorization's work, more iterations; a solve that fails gives way to the complex factors (3D with -lfd_ilu_precision half only; at k 0 the factors are real anyway)", kCmdLfd | kCmdRun},
      {"-lfd_ilu_precision", "single|double|half", "single", "storage of the factors of sdeu's block ILU (the default PC); half: bfloat16; single and half are applied in float arithmetic (use a flexible Krylov method)", kCmdLfd | kCmdRun},
      {"-lfd_operator_precision", "double|single", "double", "storage of the Krylov operator's Jacobian: single halves the bytes each product streams (float rounding, 6e-8 relative per entry); the true residual of every solution is taken in double (with sdeu's block ILU from J as float plus its bfloat16 residue, 2^-32 relative, J in double not kept)", kCmdLfd | kCmdRun},
      {"-lfd_jacobian", "exact|first_order|compact", "exact", "matrix the ILU preconditioner is built from (+ i omega V); compact: the exact one on the face-neighbour stencil", kCmdLfd | kCmdRun},
      {"-lfd_pseudo_time", "", "false", "march the SDEu in pseudo time (LU-SSOR), the paper's method", kCmdLfd | kCmdRun},
      {"-lfd_pseudo_cfl", "C", "5", "pseudo-time CFL of -lfd_pseudo_time", kCmdLfd | kCmdRun},
      {"-lfd_decay_radius", "R", "10", "blend deformation: wall distance (c_ref) where the grid stops moving", kCmdLfd | kCmdUnsteady | kCmdRun},
      {"-lfd_write_vtk", "", "true", "write the perturbation fields as VTK", kCmdLfd | kCmdRun},
      {"-lfd_write_cgns", "", "true", "write the mean flow and perturbation fields as CGNS (lfd.cgns)", kCmdLfd | kCmdRun},
      {"-lfd_steady_command", "", "true", "lfd, unsteady: run the steady solve first when its state is missing", kCmdLfd | kCmdUnsteady | kCmdRun},
      // flutter of the typical section (solvers/flutter_model.hpp)
      {"-flutter_a", "A", "-0.5", "elastic axis, semichords aft of mid-chord (sets the lfd pitch axis x/c = (1 + a)/2)", kCmdFlutter | kCmdUnsteady},
      {"-flutter_xalpha", "X", "0.25", "centre of mass aft of the elastic axis, semichords", kCmdFlutter | kCmdUnsteady},
      {"-flutter_ralpha2", "R2", "0.5", "squared radius of gyration about the elastic axis, semichords^2", kCmdFlutter | kCmdUnsteady},
      {"-flutter_omega_ratio", "S", "0.5", "uncoupled plunge / pitch frequency omega_h / omega_alpha", kCmdFlutter | kCmdUnsteady},
      {"-flutter_mu", "MU", "20", "mass ratio m / (pi rho b^2)", kCmdFlutter | kCmdUnsteady},
      {"-flutter_damping", "GH,GA", "0,0", "structural damping g_h, g_alpha", kCmdFlutter | kCmdUnsteady},
      {"-flutter_aero", "sdeu|theodorsen", "sdeu", "GAFs from sdeu's lfd, or Theodorsen's incompressible ones (the reference; no flow solve)", kCmdFlutter},
      {"-flutter_structure", "FILE", "",
       "a modal structure (mu; per mode: name, generalized mass, frequency, damping, lfd mode such as file:PATH) "
       "instead of the typical section (README, Flutter)",
       kCmdFlutter},
      {"-flutter_method", "pk|k|schur", "pk",
       "p-k iteration to matched k, k (V-g) with the damping crossing, or schur: the p-k point refined on the coupled "
       "eigenproblem with the lfd operator at complex s",
       kCmdFlutter},
      {"-flutter_mach", "M1,M2,...", "-mach", "Mach numbers of the flutter boundary", kCmdFlutter},
      {"-flutter_k_red", "K1,K2,...", "0,0.025,...,3", "reduced frequencies of the GAFs (given: no refinement)", kCmdFlutter},
      {"-flutter_refine", "", "true", "add two k_red at the thirds of the interval holding k_f and solve again (repeated, -flutter_refine_tol)", kCmdFlutter},
      {"-flutter_refine_tol", "T", "2e-3", "refine until V_f changes by less than T (relative; 3 passes at most)", kCmdFlutter},
      {"-flutter_speed_range", "V0,V1", "0.05,2", "speed index range V = U/(b omega_alpha sqrt(mu)) of the sweep", kCmdFlutter},
      {"-flutter_speeds", "N", "400", "speeds of the p-k sweep (k method: 8 N reduced frequencies)", kCmdFlutter},
      {"-flutter_plots", "", "true", "write the V-g, V-f and boundary figures (scripts/plot_flutter.py)", kCmdFlutter},
      // time domain
      {"-unsteady_mode", "M", "pitch", "motion mode", kCmdUnsteady},
      {"-unsteady_k_red", "K", "0.1", "reduced frequency", kCmdUnsteady},
      {"-unsteady_amplitude", "A", "1", "amplitude (degrees for pitch, chords for plunge)", kCmdUnsteady},
      {"-unsteady_periods", "N", "3", "periods to march (the least, with -unsteady_periodic_tol)", kCmdUnsteady},
      {"-unsteady_periodic_tol", "T", "0", "go on period by period until the first harmonics change by at most T", kCmdUnsteady},
      {"-unsteady_max_periods", "N", "50", "the most periods marched with -unsteady_periodic_tol", kCmdUnsteady},
      {"-unsteady_steps_per_period", "N", "64", "physical time steps per period", kCmdUnsteady},
      {"-unsteady_inner_rtol", "R", "1e-8", "inner Newton tolerance per step", kCmdUnsteady},
      {"-unsteady_inner_max_it", "N", "20", "inner Newton iterations at most", kCmdUnsteady},
      {"-unsteady_operator", "exact|lagged", "exact", "inner Krylov operator: the Jacobian at each Newton iterate, or that of the lagged factors (chord)", kCmdUnsteady},
      {"-unsteady_pc_lag", "N", "1000", "refactor the inner ILU every N Newton iterations (across time steps)", kCmdUnsteady},
      {"-unsteady_harmonics", "N", "1", "harmonics reported", kCmdUnsteady},
      {"-unsteady_aeroelastic", "", "false", "free response of the typical section (-flutter_*) coupled to the flow; periods and steps of 2 pi/omega_alpha", kCmdUnsteady},
      {"-unsteady_speed_index", "V", "", "aeroelastic: speed index U/(b omega_alpha sqrt(mu)); with -mach it fixes omega_alpha", kCmdUnsteady},
      {"-unsteady_initial_pitch", "DEG", "0", "aeroelastic: pitch at release, degrees nose-up", kCmdUnsteady},
      {"-unsteady_initial_plunge", "H/B", "0", "aeroelastic: plunge at release, semichords down", kCmdUnsteady},
      {"-unsteady_coupling_tol", "T", "1e-7", "aeroelastic: fixed point per step until the structural state changes by at most T (relative)", kCmdUnsteady},
      {"-unsteady_coupling_max_it", "N", "30", "aeroelastic: fixed-point iterations per step at most", kCmdUnsteady},
      {"-unsteady_coupling_aitken", "", "true", "aeroelastic: Aitken relaxation of the fixed point", kCmdUnsteady},
      {"-unsteady_fit_start", "P", "1", "aeroelastic: the damping fit of alpha(t) starts after P periods", kCmdUnsteady},
  };
  return table;
}

const OptionInfo *find_option(const std::string &name) {
  for (const auto &o : option_table())
    if (name == o.name) return &o;
  return nullptr;
}

namespace {
std::size_t edit_distance(const std::string &a, const std::string &b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}
} // namespace

std::string closest_option(const std::string &name, const std::vector<std::string> &extra) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(3, name.size() / 3) + 1;
  auto consider = [&](const std::string &cand) {
    const std::size_t d = edit_distance(name, cand);
    if (d < best_d) best_d = d, best = cand;
  };
  for (const auto &o : option_table()) consider(o.name);
  for (const auto &e : extra) consider(e);
  return best;
}

std::string options_help(unsigned commands) {
  std::ostringstream os;
  for (const auto &o : option_table()) {
    if (!(o.commands & commands)) continue;
    std::string head = std::string("  ") + o.name + (o.argument[0] ? std::string(" ") + o.argument : "");
    if (head.size() < 34) head.resize(34, ' ');
    os << head << " " << o.help << " [" << o.fallback << "]\n";
  }
  return os.str();
}

} // namespace sdeu
