#!/usr/bin/env python3
"""CPU the waiting ranks of `mpirun -np 2 sdeu flutter` take while the
steady solve they spawned runs (parallel/spawned_stage.hpp: MPI_Irecv +
MPI_Test every 5 ms, nanosleep in between, instead of OpenMPI's spinning
blocking calls). Runs the flutter of Hodges & Pierce's section on a NACA
0006 C-grid of 240 x 48 cells at Mach 0.2 with the state missing, samples
/proc/PID/stat of this build's sdeu-complex (flutter) and sdeu-real (steady)
processes every 0.1 s, and prints, for the window in which both steady ranks
run: its wall time, the steady ranks' CPU (since their start) and the
flutter ranks' CPU within the window.

usage: python3 bench/mpi_spawn_wait.py [BUILD_DIR]   (default: build)"""
import os, subprocess, sys, tempfile, time

build = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else "build")
tick = os.sysconf("SC_CLK_TCK")


def cpu_of(prefix):
    """cumulative CPU seconds and count of the processes whose command line starts with prefix"""
    total, n = 0.0, 0
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            cmd = open(f"/proc/{pid}/cmdline", "rb").read().split(b"\0")
            if not cmd or not cmd[0].decode(errors="replace").startswith(prefix):
                continue
            f = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
            total += (int(f[11]) + int(f[12])) / tick
            n += 1
        except (OSError, IndexError):
            pass
    return total, n


out = tempfile.mkdtemp(prefix="spawn_wait_")
cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", "2", build + "/sdeu", "flutter",
       "-flutter_a", "-0.2", "-flutter_xalpha", "0.1", "-flutter_ralpha2", "0.24", "-flutter_omega_ratio", "0.4",
       "-flutter_mu", "20", "-grid_airfoil", "naca0006", "-grid_ni", "240", "-grid_ni_wake", "24", "-grid_nj", "48",
       "-farfield_vortex", "true", "-steady_write_vtk", "0", "-steady_write_cgns", "0", "-lfd_jacobian", "compact",
       "-lfd_ksp_type", "fbcgs", "-lfd_stack_modes", "true", "-lfd_ilu_precision", "half", "-flutter_mach", "0.2",
       "-flutter_k_red", "0,0.5,1", "-flutter_refine", "false", "-flutter_plots", "false", "-quiet",
       "-output_dir", out]
proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
first = last = None
while proc.poll() is None:
    real, nr = cpu_of(build + "/sdeu-real")
    flutter, nf = cpu_of(build + "/sdeu-complex")
    now = time.time()
    if nr == 2:  # both steady ranks running (not starting up, not finalizing)
        if first is None:
            first, f0 = now, flutter
        last, f1, r1, ranks = now, flutter, real, (nr, nf)
    time.sleep(0.1)
if proc.returncode != 0 or first is None:
    sys.exit("the flutter run failed or spawned nothing:\n" + proc.stdout.read().decode())
print("load average %.2f; steady stage %.2f s wall: %d steady ranks %.2f s CPU, %d waiting flutter ranks %.2f s CPU"
      % (os.getloadavg()[0], last - first, ranks[0], r1, ranks[1], f1 - f0))
