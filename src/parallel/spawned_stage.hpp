// A stage of another sdeu program run on as many MPI processes as this job,
// from inside the job: `mpirun -np N sdeu flutter` (and lfd, unsteady) needs
// the steady solve of sdeu-real when a state is missing, and OpenMPI lets a
// process start MPI once, so the stage cannot run in these processes and a
// fork would start one-process solves that do not know the job. MPI's own
// dynamic processes do it: MPI_Comm_spawn starts the stage as a job of N
// processes placed by the running MPI environment (its hostfile, its
// allocation), which joins this one through an intercommunicator.
//
// A process started by a launcher (parallel/launcher.hpp) spawns on one
// process too: a forked child would inherit the job's identity, and its
// MPI_Init fails (`mpirun -np 1 sdeu lfd` with a missing state).
//
// The spawning ranks then wait for the stage WITHOUT spinning: OpenMPI's
// blocking calls poll the network at full speed, and the stage's ranks need
// the cores these ranks hold. They post a receive of the stage's exit code
// and test it every few milliseconds, asleep in between.
//
// The stage's side (report_to_parent, main_petsc.cpp): its rank 0 sends the
// exit code to every spawning rank, and all its ranks disconnect before
// MPI_Finalize (a connected job would otherwise finalize together with us).
// A stage that dies without reporting (a signal, an exit before MPI_Init)
// does not leave us waiting: OpenMPI 4.1 aborts the whole job then
// (checked with a scratch program: a crash after MPI_Init and an exit(3)
// before it both ended the spawning job within a second).
#pragma once

#include <petscsys.h>

#include <string>
#include <vector>

#include "parallel/launcher.hpp"

namespace sdeu {

// Runs `program args...` on as many processes as comm has, from the current
// directory, oversubscribing the slots these ranks hold (they sleep while the
// stage runs); *exit_code: the stage's exit code (0: success). Collective on
// comm. A stage MPI could not start is an error naming the way round it.
PetscErrorCode run_spawned_stage(MPI_Comm comm, const std::string &program, const std::vector<std::string> &args,
                                 int *exit_code);

// In a program that may have been spawned by run_spawned_stage: sends
// exit_code to the spawning job and disconnects from it; nothing otherwise.
// Call before PetscFinalize.
PetscErrorCode report_to_parent(int exit_code);

} // namespace sdeu
