// flutter.json and summary.txt of `sdeu flutter` (PETSc-free): the flutter
// point of every Mach number, the branches (damping and frequency against
// speed, for the V-g / V-f figures of scripts/plot_flutter.py) and the
// Mach numbers whose steady or frequency-domain solve failed.
#pragma once

#include <string>
#include <vector>

#include "io/json.hpp"
#include "solvers/flutter_solver.hpp"

namespace sdeu {

// -flutter_method schur: one flutter point found from the coupled
// eigenproblem (flutter_schur.hpp), started from the p-k point on the table
struct SchurRefinement {
  FlutterPoint start;    // the p-k point it started from
  bool converged = true; // false: the Newton iterations failed, the p-k point is reported
  int speed_iterations = 0, eigen_iterations = 0, aero_evaluations = 0, solves = 0, krylov_iterations = 0;
  int preconditioners = 0; // built during these iterations
  double seconds = 0;
};

struct FlutterMachResult {
  double mach = 0;
  std::string status = "ok"; // or what failed
  FlutterResult result;
  std::vector<double> k_red;          // the reduced frequencies computed
  double speed_index_before_refinement = -1; // V_f before the last refinement pass (< 0: none)
  int refinement_passes = 0;
  double seconds_lfd = 0, seconds_total = 0;
  std::vector<SchurRefinement> schur; // -flutter_method schur: per flutter point
};

// The structure's entry of flutter.json and its line in summary.txt
Json structure_json(const TypicalSection &s);
Json structure_json(const FlutterStructure &s, const std::string &file);
std::string structure_text(const TypicalSection &s);
std::string structure_text(const FlutterStructure &s, const std::string &file);

Json flutter_json(const std::string &case_name, const Json &structure, const std::string &method,
                  const std::vector<FlutterMachResult> &machs);
std::string flutter_summary(const std::string &case_name, const std::string &structure, const std::string &method,
                            const std::vector<FlutterMachResult> &machs);

} // namespace sdeu
