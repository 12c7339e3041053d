#!/usr/bin/env python3
"""Fig. 4's voidage histogram from a run's grid snapshots (grid_NNNNN.vtr), in any bins and time windows.

The run's own voidage_histogram.csv counts every cell with eps <= 0.9 over one window from
output.average_start, in bins of 0.025. This tool recounts from the snapshots (a run with a short
output.snapshot_interval, e.g. 0.05 s), so that the histogram's peak can be examined (issue 16): bins of
--bin width, one histogram per --window T0 T1 (repeatable; default: all snapshots), and the top --skip-top
rows of the bed left out (the surface rows, where the bed's splash zone holds cells of every voidage). The
surface lies above the highest row whose mean voidage is at most 0.9. Cells with
eps <= 0.9 below that are counted; frequency = count in bin / cells counted in the window.

Usage: tools/voidage_histogram.py RUN_DIR [--bin W] [--skip-top ROWS] [--window T0 T1 ...]
Prints CSV: window_start,window_end,snapshots,voidage_low,voidage_high,frequency. Standard library only.
"""
import math
import re
import sys
from pathlib import Path

from bubble_gas_temperature import read_vtr

UPPER = 0.9  # Fig. 4: the cells with eps <= 0.9


def surface_row(nx, ny, eps):
    """The row above the highest row whose mean voidage is at most 0.9 (from the top: a bed lifted off the plate
    as a plug at the start of fluidization, with gas beneath it, still counts)."""
    for j in reversed(range(ny)):
        if sum(eps[i + nx * j] for i in range(nx)) / nx <= UPPER:
            return j + 1
    return 0


def histogram(snapshots, width, skip_top):
    bins = int(math.ceil(UPPER / width - 1e-9))
    counts = [0] * bins
    total = 0
    for nx, ny, a in snapshots:
        eps = a["voidage"]
        for j in range(max(0, surface_row(nx, ny, eps) - skip_top)):
            for i in range(nx):
                e = eps[i + nx * j]
                if e <= UPPER:
                    counts[min(bins - 1, max(0, int(e / width)))] += 1
                    total += 1
    return [(k * width, min(UPPER, (k + 1) * width), c / total if total else math.nan) for k, c in enumerate(counts)]


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 2
    run = Path(argv[1])
    width, skip_top, windows = 0.05, 0, []
    k = 2
    while k < len(argv):
        if argv[k] == "--bin":
            width, k = float(argv[k + 1]), k + 2
        elif argv[k] == "--skip-top":
            skip_top, k = int(argv[k + 1]), k + 2
        elif argv[k] == "--window":
            windows.append((float(argv[k + 1]), float(argv[k + 2])))
            k += 3
        else:
            print("unknown argument " + argv[k], file=sys.stderr)
            return 2
    if not 0 < width <= UPPER:
        print("--bin must be in (0, 0.9]", file=sys.stderr)
        return 2
    entries = [(float(t), run / f) for t, f in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"',
                                                          (run / "grid.pvd").read_text())]
    windows = windows or [(-math.inf, math.inf)]
    print("window_start,window_end,snapshots,voidage_low,voidage_high,frequency")
    for t0, t1 in windows:
        snaps = [read_vtr(f) for t, f in entries if t0 - 1e-9 <= t <= t1 + 1e-9]
        for lo, hi, freq in histogram(snaps, width, skip_top):
            print("{:g},{:g},{},{:.3f},{:.3f},{:.6f}".format(t0, t1, len(snaps), lo, hi, freq))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
