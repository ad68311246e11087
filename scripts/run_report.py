#!/usr/bin/env python3
"""The report of `sdeu run`: summary.py, then plot_results.py, in one python
process (one interpreter start and one import of each module instead of two
processes; bench/whole_process.py measures it).

Usage:
    python3 scripts/run_report.py OUTPUT_DIR [--wait]

--wait: the way `sdeu run` starts it, as its lfd stage begins
(src/cli/run_report.hpp): import matplotlib and draw the figures of the steady
state now, beside the frequency-domain solves, then wait for a line "go" on
the standard input (the lfd results are written) and make the summary and
the other figures. The end of the input without "go" (the lfd stage failed
and says why): exit 0, nothing more drawn.

Exit status: that of summary.py when it fails (the figures are then not
drawn, as before; with --wait those of the steady state are), else that of
plot_results.py.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import plot_results  # noqa: E402  (after the path)
import summary  # noqa: E402


def main(argv):
    wait = "--wait" in argv
    args = [a for a in argv if a != "--wait"]
    if len(args) != 1 or args[0] in ("-h", "--help"):
        sys.stderr.write("usage: python3 scripts/run_report.py OUTPUT_DIR [--wait]\n")
        return 0 if args and args[0] in ("-h", "--help") else 2
    drawn = []
    if wait:
        code = plot_results.main(args, part="steady", drawn=drawn)
        if code:
            return code
        if sys.stdin.readline().strip() != "go":
            return 0
    code = summary.main(args)
    if code:
        return code
    sys.stdout.flush()
    return plot_results.main(args, part="rest" if wait else "all", drawn=drawn)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
