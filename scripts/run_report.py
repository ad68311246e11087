#!/usr/bin/env python3
"""The report of `sdeu run`: summary.py, then plot_results.py, in one python
process (one interpreter start and one import of each module instead of two
processes; bench/whole_process.py measures it).

Usage:
    python3 scripts/run_report.py OUTPUT_DIR

Exit status: that of summary.py when it fails (the figures are then not
drawn, as before), else that of plot_results.py.
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import plot_results  # noqa: E402  (after the path)
import summary  # noqa: E402


def main(argv):
    if len(argv) != 1 or argv[0] in ("-h", "--help"):
        sys.stderr.write("usage: python3 scripts/run_report.py OUTPUT_DIR\n")
        return 0 if argv and argv[0] in ("-h", "--help") else 2
    code = summary.main(argv)
    if code:
        return code
    sys.stdout.flush()
    return plot_results.main(argv)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
