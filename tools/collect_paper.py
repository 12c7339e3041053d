#!/usr/bin/env python3
"""Builds the tables of docs/validation.md from the runs of scripts/reproduce-paper, from the runs' own files.

Usage: tools/collect_paper.py STUDY_DIR [--out FILE]

STUDY_DIR holds one `hotbed sweep` directory per case of the paper (STUDY_DIR/<case>/seed-<k>/, as
scripts/reproduce-paper makes them). Every figure comes from a run's summary.json, timeseries.csv,
voidage_histogram.csv or profiles.csv; each is given as the mean over the completed seeds, +- the sample
standard deviation, and [min, max] with the number of seeds. Times the paper names (Fig. 8's 2, 4 and
6.2 s, Fig. 10's 1.0-6.0 s) are scaled by the run's length scale (its time.end over the paper's length),
so a shortened test study gives the same tables at the scaled times. Writes STUDY_DIR/tables.md (or FILE).
Standard library only.
"""
import csv
import json
import math
import statistics
import sys
import tomllib
from pathlib import Path

# The paper's run length of each case (s): Fig. 8 6.2 s (its caption), Fig. 9 and Fig. 10's M at 6.0 s,
# the others 6 s (their figures name no time).
PAPER_LENGTH = {
    "fig1_k8": 6.0, "fig1_k80000": 6.0, "fig3_pp_pressure": 6.0, "fig3_pp_ambient": 6.0,
    "fig5_pp_perforated": 6.0, "fig5_pp_perforated_28k": 6.0, "fig6_pe_porous": 6.0,
    "fig8_pp_porous": 6.2, "fig8_pp_perforated": 6.2,
    "fig9a_pe_uniform": 6.0, "fig9b_pe_centre": 6.0, "fig9c_pe_centre": 6.0,
}


class Run:
    def __init__(self, path):
        self.path = path
        self.summary = json.loads((path / "summary.json").read_text())
        self.case = tomllib.loads((path / "case.resolved.toml").read_text())
        with open(path / "timeseries.csv", newline="") as f:
            rows = list(csv.reader(f))
        self.columns = {name: [num(r[i]) if i < len(r) else math.nan for r in rows[1:]]
                        for i, name in enumerate(rows[0])}
        self.end = self.case["time"]["end"]
        self.average_start = self.case["output"]["average_start"]

    def completed(self):
        return self.summary.get("status") == "completed"

    def s(self, key):
        v = self.summary.get(key)
        return math.nan if v is None or isinstance(v, str) else float(v)

    def at(self, column, t):
        """The column's value in the row nearest to t."""
        ts = self.columns["t"]
        k = min(range(len(ts)), key=lambda i: abs(ts[i] - t))
        return self.columns.get(column, [math.nan] * len(ts))[k]

    def mean_over(self, column, t0, t1=math.inf):
        vs = [v for t, v in zip(self.columns["t"], self.columns.get(column, [])) if t0 <= t <= t1 and finite(v)]
        return statistics.fmean(vs) if vs else math.nan

    def mean_difference(self, a, b, t0):
        """The mean over the rows from t0 of column a less column b, where both are finite."""
        vs = [x - y for t, x, y in zip(self.columns["t"], self.columns.get(a, []), self.columns.get(b, []))
              if t >= t0 and finite(x) and finite(y)]
        return statistics.fmean(vs) if vs else math.nan

    def bubble_gas_cooler(self, low=False):
        """Emulsion gas less bubble gas (K), mean from output.average_start (low: the lowest 3 cm)."""
        tail = "_low" if low else ""
        return self.mean_difference("emulsion_gas_temperature" + tail, "bubble_gas_temperature" + tail,
                                    self.average_start)

    def voidage_windows(self):
        """tools/voidage_histogram.py's output (study_voidage): {(t0, t1): [(low, high, frequency)]}."""
        p = self.path / "voidage_windows.csv"
        out = {}
        if p.exists():
            with open(p, newline="") as f:
                for r in csv.DictReader(f):
                    out.setdefault((float(r["window_start"]), float(r["window_end"])), []).append(
                        (float(r["voidage_low"]), float(r["voidage_high"]), num(r["frequency"])))
        return out

    def histogram(self):
        p = self.path / "voidage_histogram.csv"
        if not p.exists():
            return []
        with open(p, newline="") as f:
            return [(float(r["voidage_low"]), float(r["voidage_high"]), float(r["frequency"]))
                    for r in csv.DictReader(f)]

    def profiles(self):
        p = self.path / "profiles.csv"
        if not p.exists():
            return []
        with open(p, newline="") as f:
            return [(float(r["y"]), num(r["particle_temperature"]), num(r["gas_temperature"]))
                    for r in csv.DictReader(f)]


def num(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def finite(v):
    return isinstance(v, float) and math.isfinite(v)


def spread(values, digits=2):
    """mean +- std [min, max] (n) over the finite values."""
    vs = [v for v in values if finite(v)]
    if not vs:
        return "-"
    f = "{:.%df}" % digits
    if len(vs) == 1:
        return f.format(vs[0]) + " (1 seed)"
    return "{} +- {} [{}, {}] ({})".format(f.format(statistics.fmean(vs)), f.format(statistics.stdev(vs)),
                                          f.format(min(vs)), f.format(max(vs)), len(vs))


def runs_of(study, case):
    d = study / case
    if not d.is_dir():
        return []
    runs = []
    for r in sorted(d.glob("seed-*")):
        if (r / "summary.json").exists() and (r / "timeseries.csv").exists():
            run = Run(r)
            if run.completed():
                runs.append(run)
    return runs


def scale_of(runs, case):
    return runs[0].end / PAPER_LENGTH[case] if runs else math.nan


def dense_peak(hist, width):
    """The lower edge of the most frequent bin of `width` (bins of the file merged), cells with eps <= 0.9."""
    if not hist:
        return math.nan
    merged = {}
    for lo, _, f in hist:
        key = round(math.floor(lo / width + 1e-9) * width, 6)
        merged[key] = merged.get(key, 0.0) + f
    return max(merged.items(), key=lambda kv: kv[1])[0]


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(out) + "\n"


def where(run):
    x, y = run.at("max_particle_x", run.end), run.at("max_particle_y", run.end)
    return "({:.1f}, {:.1f}) mm".format(1e3 * x, 1e3 * y) if finite(x) else "-"


FIG9 = ["fig9a_pe_uniform", "fig9b_pe_centre", "fig9c_pe_centre"]
FIG9_MEASURES = [
    ("hottest particle, mean over the last third (K)", lambda r: r.mean_over("max_particle_temperature", r.end * 2 / 3)),
    ("99.9th percentile, mean over the last third (K)", lambda r: r.mean_over("p999_particle_temperature", r.end * 2 / 3)),
    ("hottest particle off the walls, mean over the last third (K)",
     lambda r: r.mean_over("hottest_interior_particle_temperature", r.end * 2 / 3)),
    ("hottest sampling cell, time-averaged, at the end (K)", lambda r: r.s("hottest_cell_mean_temperature")),
    ("mean particle temperature at the end (K)", lambda r: r.s("final_mean_particle_temperature")),
    ("mean bubble diameter from output.average_start (mm)", lambda r: 1e3 * r.mean_over("mean_bubble_diameter", r.average_start)),
    ("bubbles in the bed, mean count", lambda r: r.mean_over("bubble_count", r.average_start)),
]


def studies(study, runs):
    """The tables of issue 16 item 3's studies (scripts/reproduce-paper study_*), beside the figures' runs."""
    md = []
    mu0 = {c: runs_of(study / "study_mu0", c) for c in FIG9}
    if any(mu0.values()):
        rows = []
        for label, f in FIG9_MEASURES[:5]:
            rows.append([label] + [spread([f(r) for r in rs]) for c in FIG9 for rs in (runs[c], mu0[c])])
        md += ["## Study: Fig. 9 with frictionless side walls and plate (particles.wall_friction = 0)\n",
               table(["", "(a) mu_w 0.3", "(a) mu_w 0", "(b) mu_w 0.3", "(b) mu_w 0", "(c) mu_w 0.3", "(c) mu_w 0"],
                     rows)]
    plates = ["fig8_pp_porous", "fig8_pp_perforated"]
    cat = {c: runs_of(study / "study_catalyst", c) for c in plates}
    if any(cat.values()):
        rows = []
        inlet = lambda r: r.case["gas"]["inlet_temperature"]
        for t in (2.0, 4.0, 6.2):
            rows.append(["mean particle rise above the inlet at {:g} s (K)".format(t)] +
                        [spread([r.at("mean_particle_temperature", t * r.end / 6.2) - inlet(r) for r in rs], 3)
                         for c in plates for rs in (runs[c], cat[c])])
        for t in (2.0, 4.0, 6.2):
            rows.append(["outlet gas rise at {:g} s (K)".format(t)] +
                        [spread([r.at("outlet_gas_temperature", t * r.end / 6.2) - inlet(r) for r in rs], 3)
                         for c in plates for rs in (runs[c], cat[c])])
        rows.append(["emulsion - bubble gas from output.average_start (K)"] +
                    [spread([r.bubble_gas_cooler() for r in rs], 3) for c in plates for rs in (runs[c], cat[c])])
        rows.append(["the same in the lowest 3 cm (K)"] +
                    [spread([r.bubble_gas_cooler(low=True) for r in rs], 3) for c in plates for rs in (runs[c], cat[c])])
        md += ["## Study: PP's catalyst, Eq. (6)'s 2.52e-10 kg against Table 2's 7.0e-10 kg (Fig. 8's beds)\n",
               "The paper: outlet gas and particles about 3 K above the inlet after several seconds; bubble gas "
               "2-3 K cooler than the emulsion's.\n",
               table(["", "porous, Eq. (6)", "porous, 7.0e-10", "perforated, Eq. (6)", "perforated, 7.0e-10"], rows)]
    vd = study / "study_voidage"
    laws = [("fig3_pp_pressure", "gidaspow (default)"), ("fig3_pp_pressure_paper", "paper (printed A.9-A.10)")]
    vruns = {c: runs_of(vd, c) for c, _ in laws}
    if any(vruns.values()):
        rows = []
        for c, label in laws:
            for r in vruns[c]:
                for (t0, t1), hist in sorted(r.voidage_windows().items()):
                    counted = [h for h in hist if finite(h[2])]
                    if not counted:
                        continue
                    peak = max(counted, key=lambda h: h[2])
                    freq = {round(lo, 3): f for lo, _, f in hist}
                    rows.append([label, r.path.name, "{:g}-{:g} s".format(t0, t1),
                                 "{:.2f}-{:.2f}".format(peak[0], peak[1])] +
                                ["{:.3f}".format(freq.get(lo, math.nan)) for lo in (0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75)])
                rows.append([label, r.path.name, "run's own, from {:g} s".format(r.average_start),
                             "{:.3f} (lower edge, 0.05 bins)".format(dense_peak(r.histogram(), 0.05))] + [""] * 7)
        md += ["## Study: the 3.1 MPa dense phase at a resolved step (2.6e-6 s), two drag forms\n",
               "tools/voidage_histogram.py over the grid snapshots (every 0.05 s), bins of 0.05, cells with eps <= "
               "0.9 below the surface less its top 3 rows; the paper: peak 0.55-0.6.\n",
               table(["drag", "seed", "window", "peak bin", "0.45", "0.50", "0.55", "0.60", "0.65", "0.70", "0.75"],
                     rows)]
    step_cases = ["fig9c_pe_centre", "fig8_pp_perforated"]
    step = {c: runs_of(study / "study_step", c) for c in step_cases}
    if any(step.values()):
        rows = []
        for label, f in FIG9_MEASURES:
            rows.append([label] + [spread([f(r) for r in rs]) for c in step_cases for rs in (runs[c], step[c])])
        md += ["## Study: Table 1's step (3.6 steps per contact, e = 1.003) against a resolved step (2.6e-6 s)\n",
               table(["", "Fig. 9 (c), Table 1's step", "Fig. 9 (c), 2.6e-6 s", "Fig. 8 perforated, Table 1's",
                      "Fig. 8 perforated, 2.6e-6 s"], rows)]
    return md


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 2
    study = Path(argv[1])
    out = Path(argv[argv.index("--out") + 1]) if "--out" in argv else study / "tables.md"
    runs = {case: runs_of(study, case) for case in PAPER_LENGTH}
    md = ["# hotbed beside the paper: tables from `{}`\n".format(study),
          "Made by `tools/collect_paper.py` from the runs' own files; each figure is the mean over the "
          "completed seeds +- the sample standard deviation [min, max] (seeds).\n"]

    # Runs
    rows = []
    for case, rs in runs.items():
        if rs:
            rows.append([case, "{:g}".format(rs[0].end), "{:g}".format(scale_of(rs, case)), str(len(rs)),
                         spread([r.s("wall_seconds_per_simulated_second") for r in rs], 1)])
        else:
            rows.append([case, "-", "-", "0", "-"])
    md += ["## Runs\n", table(["case", "time.end (s)", "length scale", "seeds", "wall s per sim s"], rows)]
    # Table 3: the paper's CPU time per simulated second, 1999 (FMV-6266T6), against these runs'
    table3 = [("PP, PE reaction", "about 12 h = 43,200 s",
               [c for c in PAPER_LENGTH if not c.startswith("fig3_pp_ambient") and not c.startswith("fig3_pp_pressure")]),
              ("PP, ambient, no reaction", "about 20 h = 72,000 s", ["fig3_pp_ambient"])]
    rows = []
    for label, paper, cs in table3:
        speeds = [r.s("wall_seconds_per_simulated_second") for c in cs for r in runs[c]
                  if runs[c] and r.case["particles"]["count"] == 14000 and r.case["particles"]["spring_constant"] == 800]
        rows.append([label, paper, spread(speeds, 1)])
    md += ["Table 3 (CPU time for 1 s of real time) beside hotbed's wall seconds per simulated second (the "
           "14,000-particle beds at k = 800 N/m, settling included, on this machine and its thread count):\n",
           table(["", "paper (Table 3)", "hotbed"], rows)]

    def have(*cases):
        return all(runs[c] for c in cases)

    # Fig. 1: the spring constant
    cases = ["fig1_k8", "fig5_pp_perforated", "fig1_k80000"]
    if any(runs[c] for c in cases):
        # one window for the three springs: the second half of the k = 8 and 80,000 runs (shorter than
        # k = 800's 6 s at --fig1-length below 6), k = 800's run over the same times
        t1 = min((r.end for c in ("fig1_k8", "fig1_k80000") for r in runs[c]), default=None)
        if t1 is None:
            t1 = min(r.end for r in runs["fig5_pp_perforated"])
        t0 = 0.5 * t1
        rows = []
        for c, k in zip(cases, ["8", "800", "80,000"]):
            rs = runs[c]
            rows.append([k, spread([r.mean_over("bed_height", t0, t1) * 1e3 for r in rs], 1),
                         spread([r.mean_over("pressure_drop", t0, t1) for r in rs], 1),
                         spread([r.mean_over("bubble_count", t0, t1) for r in rs], 1),
                         spread([r.mean_over("mean_bubble_diameter", t0, t1) * 1e3 for r in rs], 1),
                         spread([r.at("mean_particle_temperature", t1) for r in rs], 2)])
        md += ["## Fig. 1: spring constant (PP, perforated plate, Fig. 5 (a)'s conditions)\n",
               "Means over {:g}-{:g} s, the second half of the k = 8 and 80,000 runs, k = 800's (Fig. 5 (a)'s) "
               "longer run over the same times. The paper: the macroscopic behaviour does not change.\n".format(t0, t1),
               table(["k (N/m)", "bed height (mm)", "pressure drop (Pa)", "bubbles", "bubble diameter (mm)",
                      "mean particle T at {:g} s (K)".format(t1)], rows)]

    # Figs. 3-4: pressure
    cases = ["fig3_pp_pressure", "fig3_pp_ambient"]
    if any(runs[c] for c in cases):
        rows = []
        for label, key in [("bubbles in the bed (mean count)", "bubble_count"),
                           ("mean bubble diameter (mm)", "mean_bubble_diameter"),
                           ("pressure drop (Pa)", "pressure_drop"), ("bed height (mm)", "bed_height")]:
            scale = 1e3 if key in ("mean_bubble_diameter", "bed_height") else 1.0
            rows.append([label] + [spread([r.mean_over(key, r.average_start) * scale for r in runs[c]], 1)
                                   for c in cases])
        for width in (0.025, 0.05):
            rows.append(["dense-phase voidage peak, lower edge of the {:g} bin".format(width)] +
                        [spread([dense_peak(r.histogram(), width) for r in runs[c]], 3) for c in cases])
        md += ["## Figs. 3-4: pressure (PP, porous plate, 3 u_mf, no reaction)\n",
               "Means from output.average_start; the voidage histogram over the cells with eps <= 0.9 "
               "(the paper: peak 0.55-0.6 at 3.1 MPa, 0.45-0.5 ambient).\n",
               table(["", "3.1 MPa", "ambient"], rows)]
        # the histogram in 0.05 bins, mean over the seeds
        bins = {}
        for c in cases:
            for r in runs[c]:
                for lo, _, f in r.histogram():
                    key = round(math.floor(lo / 0.05 + 1e-9) * 0.05, 6)
                    bins.setdefault(key, {}).setdefault(c, {}).setdefault(str(r.path), 0.0)
                    bins[key][c][str(r.path)] += f
        keys = [k for k in sorted(bins) if k >= 0.35]
        if keys:
            rows = [[c] + ["{:.3f}".format(statistics.fmean(bins[k][c].values())) if c in bins[k] else "-"
                           for k in keys] for c in cases]
            md += ["Voidage frequency, bins of 0.05 (lower edge), mean over the seeds:\n",
                   table(["eps"] + ["{:.2f}".format(k) for k in keys], rows)]

    # Figs. 5-6: temperature snapshots
    cases = ["fig5_pp_perforated", "fig5_pp_perforated_28k", "fig6_pe_porous"]
    if any(runs[c] for c in cases):
        rows = []
        for c in cases:
            rs = runs[c]
            rows.append([c, spread([r.s("final_mean_particle_temperature") for r in rs]),
                         spread([r.s("final_outlet_gas_temperature") for r in rs]),
                         spread([r.s("final_max_particle_temperature") for r in rs]),
                         spread([r.s("final_p999_particle_temperature") for r in rs]),
                         spread([r.s("hottest_cell_mean_temperature") for r in rs]),
                         spread([r.bubble_gas_cooler() for r in rs], 3),
                         spread([r.bubble_gas_cooler(low=True) for r in rs], 3)])
        md += ["## Figs. 5-6: temperatures at the end\n",
               "Bubble gas: the cells below the surface with eps > 0.8; emulsion gas: eps < 0.6; the difference "
               "averaged over the output rows from output.average_start (the paper: 2-3 K for PP).\n",
               table(["case", "mean particle (K)", "outlet gas (K)", "hottest particle (K)",
                      "99.9th percentile (K)", "hottest sampling cell (K)", "emulsion - bubble gas (K)",
                      "the same, lowest 3 cm (K)"], rows)]

    # Fig. 7: vertical profiles
    cases = [("fig8_pp_porous", "(a) PP, porous plate"), ("fig6_pe_porous", "(b) PE, porous plate")]
    for c, label in cases:
        rs = runs[c]
        if not rs or not rs[0].profiles():
            continue
        heights = [0.002, 0.013, 0.024, 0.035, 0.046, 0.067, 0.1, 0.144]
        def near(r, h, i):
            p = r.profiles()
            return min(p, key=lambda row: abs(row[0] - h))[i]
        rows = [["particles (K)"] + [spread([near(r, h, 1) for r in rs]) for h in heights],
                ["gas (K)"] + [spread([near(r, h, 2) for r in rs]) for h in heights]]
        md += ["## Fig. 7 {}: vertical profiles from output.average_start\n".format(label),
               table(["height (mm)"] + ["{:.0f}".format(1e3 * h) for h in heights], rows)]

    # Fig. 8: the distributor
    cases = ["fig8_pp_porous", "fig8_pp_perforated"]
    if any(runs[c] for c in cases):
        rows = []
        f8 = [r for c in cases for r in runs[c]]
        scale = f8[0].end / 6.2
        inlet = lambda r: r.case["gas"]["inlet_temperature"]
        for t in (2.0, 4.0, 6.2):
            rows.append(["mean particle rise above the inlet at {:g} s (K)".format(t * scale)] +
                        [spread([r.at("mean_particle_temperature", t * scale) - inlet(r) for r in runs[c]], 3)
                         for c in cases])
        for label, key in [("mean particle temperature (K)", "final_mean_particle_temperature"),
                           ("outlet gas temperature (K)", "final_outlet_gas_temperature"),
                           ("hottest particle (K)", "final_max_particle_temperature"),
                           ("99.9th percentile particle (K)", "final_p999_particle_temperature"),
                           ("hottest sampling cell, time-averaged (K)", "hottest_cell_mean_temperature"),
                           ("hottest particle off the walls (K)", "final_hottest_interior_particle_temperature"),
                           ("degree of mixing M", "final_mixing_sigma_over_sigma0")]:
            rows.append([label] + [spread([r.s(key) for r in runs[c]], 3) for c in cases])
        rows.append(["emulsion - bubble gas from output.average_start (K)"] +
                    [spread([r.bubble_gas_cooler() for r in runs[c]], 3) for c in cases])
        rows.append(["the same in the lowest 3 cm (K)"] +
                    [spread([r.bubble_gas_cooler(low=True) for r in runs[c]], 3) for c in cases])
        rows.append(["hottest sampling cell, where (x, y mm)"] +
                    ["; ".join("({:.0f}, {:.0f})".format(1e3 * r.s("hottest_cell_x"), 1e3 * r.s("hottest_cell_y"))
                               for r in runs[c]) for c in cases])
        rows.append(["hottest particle at the end, where"] + ["; ".join(where(r) for r in runs[c]) for c in cases])
        rows.append(["energy imbalance (worst)"] +
                    ["{:.1e}".format(max(abs(r.s("energy_imbalance")) for r in runs[c])) if runs[c] else "-"
                     for c in cases])
        md += ["## Fig. 8: porous against perforated plate (PP, 3 u_mf), at t = {:g} s\n".format(f8[0].end),
               table(["", "porous plate", "perforated plate (5 holes)"], rows)]

    # Figs. 9-10: the non-uniform feed
    cases = ["fig9a_pe_uniform", "fig9b_pe_centre", "fig9c_pe_centre"]
    if any(runs[c] for c in cases):
        rs9 = [r for c in cases for r in runs[c]]
        end = rs9[0].end
        scale = end / 6.0
        window = (end * 2.0 / 3.0, end)
        measures = [
            ("hottest particle, mean over the last third (K)", lambda r: r.mean_over("max_particle_temperature", *window)),
            ("99.9th percentile, mean over the last third (K)", lambda r: r.mean_over("p999_particle_temperature", *window)),
            ("hottest particle off the walls, mean over the last third (K)",
             lambda r: r.mean_over("hottest_interior_particle_temperature", *window)),
            ("hottest sampling cell, time-averaged, at the end (K)", lambda r: r.s("hottest_cell_mean_temperature")),
            ("peak of the hottest particle (K)", lambda r: r.s("peak_particle_temperature")),
            ("mean particle temperature at the end (K)", lambda r: r.s("final_mean_particle_temperature")),
            ("outlet gas at the end (K)", lambda r: r.s("final_outlet_gas_temperature")),
            ("particles above the softening point at the end", lambda r: r.s("particles_above_softening")),
        ]
        rows = [[label] + [spread([f(r) for r in runs[c]]) for c in cases] for label, f in measures]
        for t in (1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0):
            rows.append(["M = sigma/sigma_0 at {:g} s".format(t * scale)] +
                        [spread([r.at("mixing_sigma_over_sigma0", t * scale) for r in runs[c]], 3) for c in cases])
        rows.append(["sigma/sigma_r at the end"] +
                    [spread([r.at("mixing_sigma_over_sigmar", end) for r in runs[c]], 3) for c in cases])
        md += ["## Figs. 9-10: non-uniform feed (PE, mean 3 u_mf), t = {:g} s\n".format(end),
               "The last third: {:g}-{:g} s. The paper: (a) < (b) < (c), (c) above PE's softening point.\n"
               .format(*window), table(["", "(a) uniform", "(b) 9.33 / 2.5 u_mf", "(c) 15.67 / 2.0 u_mf"], rows)]
        if have(*cases):
            seeds = sorted({r.path.name for r in rs9})
            rank_rows = []
            for label, f in measures[:5]:
                holds = 0
                n = 0
                for s in seeds:
                    vals = [next((f(r) for r in runs[c] if r.path.name == s), math.nan) for c in cases]
                    if all(finite(v) for v in vals):
                        n += 1
                        holds += vals[0] < vals[1] < vals[2]
                means = [statistics.fmean([f(r) for r in runs[c]]) for c in cases]
                order = " < ".join(k for _, k in sorted(zip(means, ["(a)", "(b)", "(c)"])))
                rank_rows.append([label, order, "{} of {}".format(holds, n)])
            md += ["Ranking by each measure (of the seed means), and in how many seeds (a) < (b) < (c) holds:\n",
                   table(["measure", "order of the means", "seeds with (a) < (b) < (c)"], rank_rows)]

    md += studies(study, runs)
    out.write_text("\n".join(md))
    print("tables: {}".format(out))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
