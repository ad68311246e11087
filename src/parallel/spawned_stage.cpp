#include "parallel/spawned_stage.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <climits>
#include <ctime>

namespace sdeu {

namespace {
constexpr int kExitCodeTag = 4716;
}

PetscErrorCode run_spawned_stage(MPI_Comm comm, const std::string &program, const std::vector<std::string> &args,
                                 int *exit_code) {
  PetscMPIInt size, rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  std::vector<char *> argv;
  for (const auto &a : args) argv.push_back(const_cast<char *>(a.c_str()));
  argv.push_back(nullptr);
  char cwd[PATH_MAX];
  PetscCheck(::getcwd(cwd, sizeof cwd), comm, PETSC_ERR_SYS, "cannot read the current directory: %s", std::strerror(errno));
  MPI_Info info;
  PetscCallMPI(MPI_Info_create(&info));
  // the stage's ranks take the slots of ours, which sleep meanwhile (an
  // OpenMPI key; other MPIs ignore keys they do not know)
  PetscCallMPI(MPI_Info_set(info, "map_by", "slot:OVERSUBSCRIBE"));
  PetscCallMPI(MPI_Info_set(info, "wdir", cwd)); // relative paths of the case as here
  // a failed spawn returns here (with a message) instead of aborting the job
  MPI_Comm errors_return, stage = MPI_COMM_NULL;
  PetscCallMPI(MPI_Comm_dup(comm, &errors_return));
  PetscCallMPI(MPI_Comm_set_errhandler(errors_return, MPI_ERRORS_RETURN));
  std::vector<int> codes(static_cast<std::size_t>(size), MPI_SUCCESS);
  const int err = MPI_Comm_spawn(program.c_str(), argv.data(), size, info, 0, errors_return, &stage, codes.data());
  PetscCallMPI(MPI_Info_free(&info));
  PetscCallMPI(MPI_Comm_free(&errors_return));
  PetscCheck(err == MPI_SUCCESS, comm, PETSC_ERR_LIB,
             "MPI could not start %s on %d processes (MPI_Comm_spawn) for the steady state this command needs; "
             "run mpirun -np %d sdeu steady with the same options first", program.c_str(), int(size), int(size));
  int code = -1, done = 0;
  MPI_Request request;
  PetscCallMPI(MPI_Irecv(&code, 1, MPI_INT, 0, kExitCodeTag, stage, &request));
  const std::timespec nap = {0, 5000000}; // 5 ms: nothing next to a flow solve, no CPU taken
  for (;;) {
    PetscCallMPI(MPI_Test(&request, &done, MPI_STATUS_IGNORE));
    if (done) break;
    ::nanosleep(&nap, nullptr);
  }
  PetscCallMPI(MPI_Comm_disconnect(&stage));
  *exit_code = code;
  PetscFunctionReturn(0);
}

PetscErrorCode report_to_parent(int exit_code) {
  MPI_Comm parent;
  PetscMPIInt rank, parents;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_get_parent(&parent));
  if (parent == MPI_COMM_NULL) PetscFunctionReturn(0);
  PetscCallMPI(MPI_Comm_rank(MPI_COMM_WORLD, &rank));
  PetscCallMPI(MPI_Comm_remote_size(parent, &parents));
  if (rank == 0)
    for (int r = 0; r < parents; ++r) PetscCallMPI(MPI_Send(&exit_code, 1, MPI_INT, r, kExitCodeTag, parent));
  PetscCallMPI(MPI_Comm_disconnect(&parent));
  PetscFunctionReturn(0);
}

} // namespace sdeu
