// sdeu-real / sdeu-complex: the sub-commands as PETSc programs (see main.cpp
// for which flavour runs which). Usage: COMMAND [CASE.opts] [options]. The
// case file is PETSc's options file, so the command line overrides it.
#include <petscsys.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "cli/app.hpp"
#include "cli/app_common.hpp"
#include "cli/option_table.hpp"
#include "cli/options.hpp"
#include "parallel/spawned_stage.hpp"

namespace {

// One clear line per error: the message of the error's origin, not PETSc's
// traceback. (Run with -sdeu_traceback for the full PETSc trace.)
PetscErrorCode one_line_error_handler(MPI_Comm, int line, const char *fun, const char *file, PetscErrorCode n,
                                      PetscErrorType p, const char *mess, void *) {
  if (p == PETSC_ERROR_INITIAL) {
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank == 0) {
      if (mess && mess[0]) std::fprintf(stderr, "sdeu: error: %s\n", mess);
      else std::fprintf(stderr, "sdeu: error %d in %s (%s:%d)\n", int(n), fun, file, line);
    }
  }
  return n;
}

std::string base_name(const std::string &path) {
  std::string b = path.substr(path.find_last_of('/') + 1);
  const auto dot = b.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? b : b.substr(0, dot);
}

} // namespace

int main(int argc, char **argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s COMMAND [CASE.opts] [options]\n", argv[0]);
    return 2;
  }
  sdeu::AppContext ctx;
  ctx.command = argv[1];
  std::vector<char *> args = {argv[0]};
  int first = 2;
  if (argc > 2 && argv[2][0] != '-') {
    ctx.case_file = argv[2];
    first = 3;
    std::FILE *f = std::fopen(ctx.case_file.c_str(), "r");
    if (!f) {
      std::fprintf(stderr, "sdeu: error: cannot read case file '%s': %s\n", ctx.case_file.c_str(), std::strerror(errno));
      return 1;
    }
    std::fclose(f);
  }
  for (int i = first; i < argc; ++i) args.push_back(argv[i]);
  int nargs = int(args.size());
  args.push_back(nullptr); // argv[argc] == NULL, before taking the pointer
  char **pargv = args.data();

  bool traceback = false;
  for (int i = 1; i < nargs; ++i) traceback = traceback || !std::strcmp(pargv[i], "-sdeu_traceback");
  if (!traceback) PetscPushErrorHandler(one_line_error_handler, nullptr);
  PetscErrorCode ierr = PetscInitialize(&nargs, &pargv, ctx.case_file.empty() ? nullptr : ctx.case_file.c_str(),
                                        "sdeu: see sdeu --help\n");
  if (ierr) return 1;
  if (!traceback) PetscPushErrorHandler(one_line_error_handler, nullptr);

  ctx.comm = PETSC_COMM_WORLD;
  ctx.argc = int(args.size()) - 1; // args still holds the original command-line options
  ctx.argv = args.data();
  ctx.case_name = ctx.case_file.empty() ? "default" : base_name(ctx.case_file);
  ctx.output_dir = "out/" + ctx.case_name;
  ierr = sdeu::opt::get_string("-output_dir", &ctx.output_dir);
  if (!ierr) ierr = sdeu::opt::get_bool("-quiet", &ctx.quiet);
  if (!ierr) ierr = sdeu::opt::get_string("-sdeu_caller", &ctx.caller);
  // before any work: options of another sub-command, an output directory that
  // cannot be written (found after a solve of hours, it would lose it)
  if (!ierr) ierr = sdeu::check_command_line(ctx);
  if (!ierr) ierr = sdeu::prepare_output(ctx);
  if (!ierr) {
    if (ctx.command == "grid") ierr = sdeu::app_grid(ctx);
#if defined(PETSC_USE_COMPLEX)
    else if (ctx.command == "lfd") ierr = sdeu::app_lfd(ctx);
    else if (ctx.command == "flutter") ierr = sdeu::app_flutter(ctx);
#else
    else if (ctx.command == "steady") ierr = sdeu::app_steady(ctx);
    else if (ctx.command == "unsteady") ierr = sdeu::app_unsteady(ctx);
#endif
    else {
      std::fprintf(stderr, "sdeu: error: command '%s' is not served by %s\n", ctx.command.c_str(), argv[0]);
      ierr = PETSC_ERR_ARG_WRONG;
    }
  }
  PetscOptionsSetValue(nullptr, "-options_left", "0"); // sdeu checks its own options
  // a stage spawned by a distributed sdeu (a missing steady state): its exit code to that job
  if (sdeu::report_to_parent(ierr ? 1 : 0)) ierr = PETSC_ERR_LIB;
  const PetscErrorCode fin = PetscFinalize();
  return ierr || fin ? 1 : 0;
}
