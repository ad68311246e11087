// The report stage of `sdeu run`: scripts/run_report.py (the summary, then the
// figures, in one python process), started by the lfd stage when it begins,
// so that the interpreter's start, matplotlib's import and the figures of the
// steady state overlap the frequency-domain solves on the second core; it
// draws the rest when told that the lfd results are written. One process
// less than a separate report stage (whose MPI and PETSc start-up it saved).
#pragma once

#include <petscsys.h>

#include <sys/types.h>

#include "cli/app.hpp"

namespace sdeu {

class ReportProcess {
public:
  ReportProcess() = default;
  ReportProcess(const ReportProcess &) = delete;
  ReportProcess &operator=(const ReportProcess &) = delete;
  // not finished (an error in the lfd stage): the script is told nothing,
  // reads the end of its input, exits without drawing; waited for here
  ~ReportProcess();
  // run_report.py OUTPUT_DIR --wait, its standard input a pipe from here
  // (on the first rank of ctx.comm only)
  PetscErrorCode start(const AppContext &ctx);
  // the lfd results are written: "go" to the script, then its exit status
  // (an error naming it when not 0, on every rank; collective)
  PetscErrorCode finish(const AppContext &ctx);

private:
  pid_t pid_ = -1;
  int fd_ = -1; // the pipe's write end
  int wait_child();
};

} // namespace sdeu
