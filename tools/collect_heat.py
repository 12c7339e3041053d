#!/usr/bin/env python3
"""The table of docs/validation.md section 9 (issue 14, item 5) from scripts/heat-study's runs.

For each figure and variant (paper, conduction, cooled, conduction_every_step) from its own timeseries.csv: the bed's mean particle
temperature at the end, the hottest particle (at the end, and the largest over the last averaging window),
the 99.9th percentile, the hottest particle not touching a wall, the hottest sampling cell's mean
(time-averaged from output.average_start, its value at the end) and the mean heat to the walls over the
window. Differences are against the paper's assumptions.
    tools/collect_heat.py DIR
"""
import csv
import json
import sys
from pathlib import Path

VARIANTS = [("paper", "paper's assumptions"), ("conduction", "+ contact conduction, gas lens"),
            ("cooled", "+ cooled side walls and plate"),
            ("conduction_every_step", "+ conduction, gas lens, in every step")]


def load(run):
    with open(run / "timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    case = json.load(open(run / "summary.json"))
    return rows, case


def window(rows, start):
    return [r for r in rows if float(r["t"]) >= start] or rows[-1:]


def measures(run):
    rows, _ = load(run)
    text = (run / "case.resolved.toml").read_text()
    start = 0.0
    for line in text.splitlines():
        s = line.split("#")[0].strip()
        if s.startswith("average_start"):
            start = float(s.split("=")[1])
    win = window(rows, start)
    last = rows[-1]
    f = lambda r, k: float(r[k])
    mean = lambda k: sum(f(r, k) for r in win) / len(win)
    return {
        "t": f(last, "t"),
        "mean": f(last, "mean_particle_temperature"),
        "max_end": f(last, "max_particle_temperature"),
        "max_win": max(f(r, "max_particle_temperature") for r in win),
        "p999": mean("p999_particle_temperature"),
        "interior": mean("hottest_interior_particle_temperature"),
        "cell": f(last, "hottest_cell_mean_temperature"),
        "cell_xy": (f(last, "hottest_cell_x"), f(last, "hottest_cell_y")),
        "walls": mean("heat_to_walls") if "heat_to_walls" in last else 0.0,
        "window": (float(win[0]["t"]), f(last, "t")),
    }


def main():
    out = Path(sys.argv[1])
    print("| figure | run | t (s) | mean T_p (K) | hottest at end (K) | hottest in window (K) | p99.9 (K) | "
          "hottest interior (K) | hottest cell mean (K) at (x, y) mm | heat to walls (W) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for fig in sorted(p for p in out.iterdir() if p.is_dir()):
        base = None
        for variant, label in VARIANTS:
            run = fig / variant
            if not (run / "summary.json").exists():
                continue
            m = measures(run)
            if base is None:
                base = m

            def cell(k):
                if m is base:
                    return f"{m[k]:.2f}"
                return f"{m[k]:.2f} ({m[k] - base[k]:+.2f})"
            x, y = m["cell_xy"]
            print(f"| {fig.name} | {label} | {m['t']:.2f} | {cell('mean')} | {cell('max_end')} | {cell('max_win')} | "
                  f"{cell('p999')} | {cell('interior')} | {cell('cell')} at ({1e3 * x:.0f}, {1e3 * y:.0f}) | "
                  f"{m['walls']:.3f} |")
    w = base["window"] if base else (0, 0)
    print(f"\nWindow: the last output.average_start..end of each run (here {w[0]:.2f}-{w[1]:.2f} s for the last "
          "figure); in parentheses the difference from the paper's assumptions.")


if __name__ == "__main__":
    main()
