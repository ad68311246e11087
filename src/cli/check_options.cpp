// The unknown-option check (see app.hpp). PETSc reports options nobody read;
// those are judged against sdeu's own table and the solver prefixes.
#include <petscsys.h>

#include <cstring>
#include <string>
#include <vector>

#include "cli/app.hpp"
#include "cli/option_table.hpp"

namespace sdeu {

namespace {

// PETSc-wide options that are read at start-up or at exit, not by a solver.
const char *const kPetscGlobalPrefixes[] = {"-log", "-info", "-malloc", "-options_", "-help", "-version", "-on_error",
                                            "-mpi", "-viewer", "-no_signal_handler", "-fp_trap", "-objects_dump",
                                            "-memory_view", "-check_pointer_intensity", "-history", "-skip_petscrc",
                                            "-sdeu_traceback", "-sdeu_caller", "-use_gpu_aware_mpi", "-display", "-nox", "-stack_view"};
const char *const kSolverPrefixes[] = {"-steady_", "-lfd_", "-unsteady_"};
// suffixes for suggestions on misspelled solver options
const char *const kSolverSuffixes[] = {"ksp_type", "ksp_rtol", "ksp_atol", "ksp_max_it", "ksp_monitor",
                                       "ksp_gmres_restart", "ksp_converged_reason", "ksp_view", "pc_type",
                                       "pc_factor_levels", "pc_factor_mat_solver_type", "pc_factor_mat_ordering_type",
                                       "pc_factor_fill", "ksp_monitor_true_residual", "ksp_pc_side", "mat_type"};

bool starts_with(const std::string &s, const char *p) { return s.compare(0, std::strlen(p), p) == 0; }

} // namespace

namespace {

unsigned command_bit(const std::string &command) {
  if (command == "grid") return kCmdGrid;
  if (command == "steady") return kCmdSteady;
  if (command == "lfd") return kCmdLfd | kCmdSteady;
  if (command == "unsteady") return kCmdUnsteady | kCmdSteady;
  if (command == "run") return kCmdRun;
  if (command == "flutter") return kCmdFlutter | kCmdLfd | kCmdSteady;
  return 0;
}

// "lfd, unsteady and run"
std::string command_names(unsigned mask) {
  static const std::pair<unsigned, const char *> names[] = {
      {kCmdGrid, "grid"}, {kCmdSteady, "steady"}, {kCmdLfd, "lfd"}, {kCmdUnsteady, "unsteady"}, {kCmdRun, "run"},
      {kCmdFlutter, "flutter"}};
  std::vector<std::string> list;
  for (const auto &n : names)
    if (mask & n.first) list.push_back(n.second);
  std::string out;
  for (std::size_t i = 0; i < list.size(); ++i)
    out += (i == 0 ? "" : i + 1 == list.size() ? " and " : ", ") + list[i];
  return out;
}

} // namespace

PetscErrorCode check_command_line(const AppContext &ctx) {
  PetscFunctionBeginUser;
  // the command the user typed: the caller when this one runs as its stage
  const std::string user_command = ctx.caller.empty() ? ctx.command : ctx.caller;
  const unsigned allowed = command_bit(ctx.command) | command_bit(ctx.caller);
  // solver options (KSP, PC, ...) by their prefix
  static const std::pair<const char *, unsigned> solver_of[] = {
      {"-steady_", kCmdSteady | kCmdRun}, {"-lfd_", kCmdLfd | kCmdRun | kCmdFlutter}, {"-unsteady_", kCmdUnsteady}};
  for (int i = 1; i < ctx.argc; ++i) {
    const OptionInfo *o = find_option(ctx.argv[i]);
    if (!o) {
      for (const auto &s : solver_of)
        PetscCheck(!starts_with(ctx.argv[i], s.first) || (s.second & allowed), ctx.comm, PETSC_ERR_USER_INPUT,
                   "option %s is for the solver of sdeu %s; sdeu %s does not use it (on the command line, give each "
                   "sub-command its own options; a case file may hold those of all)",
                   ctx.argv[i], command_names(s.second).c_str(), user_command.c_str());
      continue;
    }
    if (o->commands & allowed) continue;
    if (ctx.command == "grid" && (o->commands & kCmdFlow) == kCmdFlow) continue; // a case-wide flow option
    SETERRQ(ctx.comm, PETSC_ERR_USER_INPUT,
            "option %s is an option of sdeu %s; sdeu %s does not use it (on the command line, give each "
            "sub-command its own options; a case file may hold those of all)",
            o->name, command_names(o->commands).c_str(), user_command.c_str());
  }
  PetscFunctionReturn(0);
}

PetscErrorCode check_options_used(const AppContext &ctx, const char *solver_prefix, bool final) {
  PetscInt n = 0;
  char **names = nullptr, **values = nullptr;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsLeftGet(nullptr, &n, &names, &values));
  std::string problem;
  for (PetscInt i = 0; i < n && problem.empty(); ++i) {
    const std::string name = std::string("-") + names[i];
    bool global = false;
    for (const char *p : kPetscGlobalPrefixes) global = global || starts_with(name, p);
    if (global) continue;
    // one of ours, for this command or another: case files are shared (the
    // command line is checked against the command by check_command_line)
    if (find_option(name)) continue;
    const char *prefix = nullptr;
    for (const char *p : kSolverPrefixes)
      if (starts_with(name, p)) prefix = p;
    if (prefix && (!solver_prefix || std::strcmp(prefix, solver_prefix) != 0)) continue; // another command's solver
    if (prefix && !final) continue; // PETSc reads some solver options only when solving (viewers, monitors)
    // a well-formed solver option that the solver chosen does not read (a case
    // file's ILU levels under -lfd_pc_type lu): say so, it is not an error
    bool known = false;
    for (const char *sfx : kSolverSuffixes) known = known || (prefix && name == std::string(prefix) + sfx);
    if (known) {
      PetscCall(PetscFPrintf(ctx.comm, PETSC_STDERR, "sdeu: note: %s %s does not apply to the %s solver chosen; ignored\n",
                             name.c_str(), values[i] ? values[i] : "", std::string(prefix + 1, std::strlen(prefix) - 2).c_str()));
      continue;
    }
    std::vector<std::string> extra;
    if (solver_prefix)
      for (const char *s : kSolverSuffixes) extra.push_back(std::string(solver_prefix) + s);
    const std::string guess = closest_option(name, extra);
    if (prefix)
      problem = "option " + name + " was not used by the " + std::string(prefix + 1, std::strlen(prefix) - 2) +
                " solver (misspelled?)";
    else if (starts_with(name, "-ksp_") || starts_with(name, "-pc_") || starts_with(name, "-snes_"))
      problem = "option " + name + " has no solver prefix: use -steady_" + name.substr(1) + ", -lfd_" + name.substr(1) +
                " or -unsteady_" + name.substr(1);
    else
      problem = "unknown option " + name;
    if (!guess.empty() && problem.find(" has no solver prefix") == std::string::npos) problem += "; did you mean " + guess + "?";
  }
  PetscCall(PetscOptionsLeftRestore(nullptr, &n, &names, &values));
  PetscCheck(problem.empty(), ctx.comm, PETSC_ERR_USER_INPUT, "%s", problem.c_str());
  PetscFunctionReturn(0);
}

} // namespace sdeu
