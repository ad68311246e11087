// `sdeu`: the command users call. It links no PETSc: each sub-command runs in
// the program built against the PETSc flavour it needs (the two flavours
// share symbol names and cannot live in one executable):
//   grid, steady, unsteady -> sdeu-real     (real arithmetic only)
//   lfd, flutter           -> sdeu-complex  (complex amplitudes; flutter runs
//                             the steady solve in sdeu-real as lfd does)
//   run                    -> steady, then lfd, then the figures and summary
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include "cli/option_table.hpp"
#include "cli/program_dir.hpp"
#include "parallel/launcher.hpp"

namespace {


void usage(std::FILE *out) {
  std::fprintf(out,
               "sdeu %s - unsteady airfoil loads from the small-disturbance Euler equations\n\n"
               "usage: sdeu COMMAND [CASE.opts] [-option value ...] [PETSc options]\n\n"
               "commands:\n"
               "  grid      make (or read) and check the grid; writes grid.xyz, grid.json\n"
               "  steady    mean flow by Newton-Krylov; writes steady.json, cp, state, VTK\n"
               "  lfd       linear frequency-domain loads (complex); writes lfd.json, cp, VTK\n"
               "  unsteady  nonlinear time-domain reference (dual time stepping)\n"
               "  run       steady + lfd + figures and summary of a case\n"
               "  flutter   typical-section flutter from the GAFs over Mach (steady + lfd per Mach)\n\n"
               "A positional CASE.opts is read as a PETSc options file; options on the\n"
               "command line override it. Solver options take the prefixes -steady_,\n"
               "-lfd_ and -unsteady_ (e.g. -steady_pc_type lu, -lfd_ksp_monitor).\n\n"
               "options:\n%s",
               SDEU_VERSION, sdeu::options_help(sdeu::kCmdAll).c_str());
}

// OpenMPI's start-up of a process launched without mpirun (a singleton): by
// default MPI_Init forks a supporting daemon (orted) and initializes the UCX
// and hwloc GPU/PCI plug-ins, about 0.3-0.4 s per process on our machine
// (bench/whole_process.py, table "MPI start-up"). A singleton never spawns
// processes and talks to no one, so it needs none of that. Set only when this
// process was not itself started by a launcher (mpirun/srun set the variables
// parallel/launcher.hpp tests), and never over a value the user set; a child that starts
// mpirun itself must not inherit them.
void singleton_mpi_environment() {
  if (sdeu::started_by_launcher()) return;
  if (std::getenv("SDEU_MPI_DEFAULTS")) return; // SDEU_MPI_DEFAULTS=1: OpenMPI's own start-up (for measuring it)
  ::setenv("OMPI_MCA_ess_singleton_isolated", "1", 0); // no orted daemon
  ::setenv("OMPI_MCA_pml", "ob1", 0);                   // no UCX transport probing
  ::setenv("HWLOC_PLUGINS_BLACKLIST", "hwloc_gl,hwloc_opencl,hwloc_pci,hwloc_xml_libxml", 0); // no GPU/PCI discovery
}

// Transparent huge pages for the big arrays (Jacobian, ILU factors, Krylov
// vectors: hundreds of MB on the LANN paper grid). The machine's THP mode is
// `madvise`, so glibc's malloc only asks for them when told: with 4 KiB pages
// a 3D frequency-domain process takes 390 000 page faults, 8 % of its CPU
// time (one LANN frequency: 19.7 s CPU, 18.0 s with huge pages, 6 700 faults;
// bench/results/lann_ratio.md). Never over a value the user set;
// glibc before 2.35 ignores the tunable.
void huge_page_environment() { ::setenv("GLIBC_TUNABLES", "glibc.malloc.hugetlb=1", 0); }

// `launcher`: a command that starts the program (-run_mpiexec "mpirun -np 4"), empty: none
int run_program(const std::string &program, const std::vector<std::string> &args,
                const std::vector<std::string> &launcher = {}) {
  std::vector<char *> argv;
  for (const auto &a : launcher) argv.push_back(const_cast<char *>(a.c_str()));
  argv.push_back(const_cast<char *>(program.c_str()));
  for (const auto &a : args) argv.push_back(const_cast<char *>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) { std::perror("sdeu: fork"); return 1; }
  if (pid == 0) {
    if (launcher.empty()) ::execv(program.c_str(), argv.data());
    else ::execvp(argv[0], argv.data());
    std::fprintf(stderr, "sdeu: cannot run %s: %s\n", argv[0], std::strerror(errno));
    std::_Exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  std::fprintf(stderr, "sdeu: %s stopped by signal %d\n", program.c_str(), WTERMSIG(status));
  return 128 + WTERMSIG(status);
}

} // namespace

using sdeu::program_dir;

int main(int argc, char **argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "help")) {
    usage(stdout);
    return argc < 2 ? 1 : 0;
  }
  if (!std::strcmp(argv[1], "--version")) {
    std::printf("sdeu %s\n", SDEU_VERSION);
    return 0;
  }
  const std::string cmd = argv[1];
  std::vector<std::string> args(argv + 1, argv + argc);
  const std::string dir = program_dir();
  // run -run_mpiexec "LAUNCHER": the steady and lfd stages under LAUNCHER
  // (split at blanks), the report on one process. `mpirun -np N sdeu run`
  // cannot work: each stage is its own MPI program, and OpenMPI lets a rank
  // of a job initialise MPI once (the lfd stage's MPI_Init fails after the
  // steady stage's), so the launcher goes inside run instead.
  std::vector<std::string> launcher;
  if (cmd == "run")
    for (std::size_t i = 1; i < args.size(); ++i)
      if (args[i] == "-run_mpiexec") {
        if (i + 1 >= args.size() || args[i + 1].empty()) {
          std::fprintf(stderr, "sdeu: error: -run_mpiexec needs a launcher command, e.g. -run_mpiexec \"mpirun -np 4\"\n");
          return 2;
        }
        for (std::size_t a = 0, b; a < args[i + 1].size(); a = b + 1) {
          b = args[i + 1].find(' ', a);
          if (b == std::string::npos) b = args[i + 1].size();
          if (b > a) launcher.push_back(args[i + 1].substr(a, b - a));
        }
        args.erase(args.begin() + long(i), args.begin() + long(i) + 2);
        break;
      }
  const char *world = std::getenv("OMPI_COMM_WORLD_SIZE");
  if (cmd == "run" && world && std::atoi(world) > 1) {
    std::fprintf(stderr, "sdeu: error: sdeu run under mpirun (%s processes): each stage is its own MPI program and an "
                 "MPI rank starts once; give the launcher to run instead: sdeu run CASE -run_mpiexec \"mpirun -np %s\"\n",
                 world, world);
    return 2;
  }
  // (the launcher's stages must not inherit the singleton settings: set after them)
  if (launcher.empty()) singleton_mpi_environment();
  huge_page_environment();
  if (cmd == "grid" || cmd == "steady" || cmd == "unsteady") return run_program(dir + "/sdeu-real", args);
  if (cmd == "lfd" || cmd == "flutter") return run_program(dir + "/sdeu-complex", args);
  if (cmd == "run") {
    // run = steady (real) -> lfd (complex) -> summary and figures; the two
    // solver stages their own processes, told that they are stages of run
    // (they accept run's options); the lfd stage starts the report
    // (scripts/run_report.py) as it begins and lets it finish when its
    // results are written (cli/run_report.hpp)
    std::vector<std::string> stage(args);
    stage.push_back("-sdeu_caller");
    stage.push_back("run");
    stage[0] = "steady";
    int rc = run_program(dir + "/sdeu-real", stage, launcher);
    if (rc) return rc;
    stage[0] = "lfd";
    return run_program(dir + "/sdeu-complex", stage, launcher);
  }
  std::fprintf(stderr, "sdeu: unknown command '%s' (commands: grid, steady, lfd, unsteady, run, flutter; see sdeu --help)\n",
               cmd.c_str());
  return 2;
}
