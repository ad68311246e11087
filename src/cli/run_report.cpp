// The report stage of `sdeu run` (run_report.hpp), launched by the lfd stage.
#include "cli/run_report.hpp"

#include <sys/wait.h>
#include <csignal>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

namespace sdeu {

ReportProcess::~ReportProcess() {
  if (fd_ >= 0) ::close(fd_);
  if (pid_ > 0) wait_child();
}

int ReportProcess::wait_child() {
  int status = 0;
  pid_t r;
  do r = ::waitpid(pid_, &status, 0);
  while (r < 0 && errno == EINTR);
  pid_ = -1;
  if (r < 0) return 1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

PetscErrorCode ReportProcess::start(const AppContext &ctx) {
  int p[2];
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  // one report for the case, from the first rank (a stage run on several ranks)
  PetscCallMPI(MPI_Comm_rank(ctx.comm, &rank));
  if (rank != 0) PetscFunctionReturn(0);
  PetscCheck(::pipe(p) == 0, ctx.comm, PETSC_ERR_SYS, "cannot make a pipe for run_report.py: %s", std::strerror(errno));
  // SDEU_PYTHON: chosen when configured (CMakeLists.txt), an interpreter with matplotlib
  const std::string script = std::string(SDEU_SCRIPTS_DIR) + "/run_report.py";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(p[0], 0);
    ::close(p[0]);
    ::close(p[1]);
    ::execlp(SDEU_PYTHON, SDEU_PYTHON, script.c_str(), ctx.output_dir.c_str(), "--wait", (char *)nullptr);
    std::fprintf(stderr, "sdeu: cannot run %s: %s\n", SDEU_PYTHON, std::strerror(errno));
    std::_Exit(127);
  }
  ::close(p[0]);
  if (pid < 0) {
    ::close(p[1]);
    SETERRQ(ctx.comm, PETSC_ERR_SYS, "cannot start run_report.py: %s", std::strerror(errno));
  }
  pid_ = pid, fd_ = p[1];
  PetscFunctionReturn(0);
}

PetscErrorCode ReportProcess::finish(const AppContext &ctx) {
  PetscMPIInt rank;
  int rc = 0, told = 1; // (on the first rank; sent to all, so that all fail together)
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(ctx.comm, &rank));
  if (rank == 0 && pid_ <= 0) rc = -1, told = 0; // not started (a caller's error): fails below on all ranks
  if (rank == 0 && pid_ > 0) {
    // what this process printed comes before the summary
    std::fflush(stdout);
    std::fflush(stderr);
    // a script that died early: its status says why (and no SIGPIPE here)
    void (*old)(int) = std::signal(SIGPIPE, SIG_IGN);
    told = ::write(fd_, "go\n", 3) == 3;
    std::signal(SIGPIPE, old);
    ::close(fd_);
    fd_ = -1;
    rc = wait_child();
  }
  int status[2] = {rc, told};
  PetscCallMPI(MPI_Bcast(status, 2, MPI_INT, 0, ctx.comm));
  rc = status[0], told = status[1];
  PetscCheck(rc == 0, ctx.comm, PETSC_ERR_LIB, "run_report.py failed (exit %d%s) on %s", rc,
             told ? "" : "; it ended before it was told that the lfd results were written", ctx.output_dir.c_str());
  PetscFunctionReturn(0);
}

} // namespace sdeu
