"""What the MPI scaling benches share (bench/mpi_scaling.py: steady,
bench/mpi_lfd_scaling.py: lfd): the case, the strong-scaling grids and how a
sub-command is run on N ranks."""
import json
import os
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASE = os.path.join(ROOT, "cases/naca0012_m05.opts")
# the 3D case (--lann): the LANN wing's paper grid, 160 x 32 x 40 cells
LANN = os.path.join(ROOT, "cases/lann_m082.opts")
# partitions of the LANN iteration-growth tables; the cuts compared there
GROWTH_RANKS = (1, 2, 4, 8)
LANN_CUTS = (("natural (k slabs)", ["-grid_partition", "natural"]), ("default (j / jk)", []))
FINE = ["-grid_ni", "360", "-grid_nj", "60", "-grid_ni_wake", "40", "-grid_wall_spacing", "0.002"]
FINER = ["-grid_ni", "720", "-grid_nj", "120", "-grid_ni_wake", "80", "-grid_wall_spacing", "0.001"]
# the strong-scaling grids: per-process costs (start-up, reading the state,
# output on rank 0) weigh less on the larger one
STRONG = (("360 x 60", FINE), ("720 x 120", FINER))
MPI = ["mpirun", "--allow-run-as-root", "--oversubscribe"]
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def sdeu_run(sdeu, np, command, extra, out, case=CASE):
    """`sdeu COMMAND CASE -quiet -output_dir OUT EXTRA` on NP ranks (mpirun past one);
    returns the command from COMMAND on, paths relative to the source tree."""
    cmd = ([] if np == 1 else MPI + ["-np", str(np)]) + [sdeu, command, case, "-quiet", "-output_dir", out] + extra
    subprocess.run(cmd, check=True, capture_output=True, env=ENV)
    return " ".join(cmd[cmd.index(command):]).replace(os.path.join(ROOT, ""), "")


def write_results(out, name, md, res):
    """OUT/NAME.md (the lines md) and OUT/NAME.json (res); md printed"""
    os.makedirs(out, exist_ok=True)
    open(os.path.join(out, name + ".md"), "w").write("\n".join(md) + "\n")
    json.dump(res, open(os.path.join(out, name + ".json"), "w"), indent=1)
    print("\n".join(md))
