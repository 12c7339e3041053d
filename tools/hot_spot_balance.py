#!/usr/bin/env python3
"""The hottest particles of a snapshot against their own heat balance (docs/validation.md, Fig. 9 (c)).

Usage: tools/hot_spot_balance.py RUN [SNAPSHOT] [--top N] [--target T]
       tools/hot_spot_balance.py --self-test   (its Eqs. 3-5 against hand values; a unit test runs it)

RUN is a run directory (case.resolved.toml, summary.json, snapshots/particles_K.vtp and grid_K.vtr);
SNAPSHOT the index K (default: the last). For each of the N hottest particles (default 6): its temperature,
the gas temperature and interstitial velocity of its cell, the slip |u - v|, Re_p, Nu and h_p of
Ranz-Marshall (Eqs. 3-4, Re_p without voidage as the run has it), the heat release Q of Eq. (5) at its
temperature, and the quasi-steady excess over its gas Q / (h_p pi d^2) that a particle held at that slip
approaches with the time constant tau_p = m c_p / (h_p pi d^2). Then the slip below which a particle in the
hottest particle's gas would settle at --target K (default: the case's reaction.softening_temperature),
and how many particles of the snapshot are below it. 2-D equal spheres (the paper's beds); standard
library only.
"""
import json
import math
import sys
import tomllib
from pathlib import Path

from bubble_gas_temperature import read_appended, read_vtr

GAS_CONSTANT = 8.314462618  # J/mol/K


def ranz_marshall_h(slip, d, rho_g, mu, lam, cp_g):
    """Eqs. (3)-(4): h_p (W/m2/K) at slip |u - v| (Re_p without voidage, as the run has it)."""
    return (2.0 + 0.6 * (cp_g * mu / lam) ** (1 / 3) * math.sqrt(rho_g * d * slip / mu)) * lam / d


def reaction_heat(t, k_p0, activation_energy, pressure, catalyst, heat_of_polymerization):
    """Eq. (5) times -dH_r: the heat released by one particle at temperature t (K), W."""
    return k_p0 * math.exp(-activation_energy / (GAS_CONSTANT * t)) * pressure * catalyst * heat_of_polymerization


def self_test():
    """Against hand values: the PE h_p of docs/paper-numbers.md 2.5 (Re_p 622 at 3 u_mf: 429 W/m2/K), and
    Eq. (5) for a PE particle at 380 K
    (8.948e-6 exp(-10585 / (8.314462618 x 380)) x 2.1e6 x 4.06e-9 x 3.77e6 = 1.0088e-2 W)."""
    slip = 622 * 1e-5 / (20.44 * 1e-3)  # m/s
    h = ranz_marshall_h(slip, 1e-3, 20.44, 1e-5, 0.0291, 1800.0)
    q = reaction_heat(380.0, 8.948e-6, 10585.0, 2.1e6, 4.06e-9, 3.77e6)
    ok = abs(h - 429.0) < 0.5 and abs(q - 1.0088e-2) < 1e-6
    print(f"h_p at Re_p 622: {h:.2f} W/m2/K (429); Q at 380 K: {q:.5e} W (1.0088e-2): {'ok' if ok else 'FAILED'}")
    return 0 if ok else 1


def main(argv):
    args = list(argv[1:])
    if not args or args[0] in ("-h", "--help"):
        print(__doc__)
        return 2
    if args[0] == "--self-test":
        return self_test()
    top, target = 6, None
    if "--top" in args:
        k = args.index("--top"); top = int(args[k + 1]); del args[k:k + 2]
    if "--target" in args:
        k = args.index("--target"); target = float(args[k + 1]); del args[k:k + 2]
    run = Path(args[0])
    snaps = sorted((run / "snapshots").glob("particles_*.vtp"))
    if not snaps:
        print(f"{run}: no particle snapshots", file=sys.stderr)
        return 1
    index = args[1] if len(args) > 1 else snaps[-1].stem.split("_")[1]
    case = tomllib.loads((run / "case.resolved.toml").read_text())
    catalyst = float(json.loads((run / "summary.json").read_text())["catalyst_mass"])
    bed, gas, par, rx = case["bed"], case["gas"], case["particles"], case["reaction"]
    d, rho_p, cp_p = par["diameter"], par["density"], par["specific_heat"]
    rho_g, mu, lam, cp_g = gas["density"], gas["viscosity"], gas["thermal_conductivity"], gas["specific_heat"]
    target = rx["softening_temperature"] if target is None else target
    re_factor = 0.6 * (cp_g * mu / lam) ** (1 / 3)  # Eq. (3)'s 0.6 Pr^(1/3), to invert h_p for the slip
    surface, heat_capacity = math.pi * d * d, rho_p * math.pi / 6 * d ** 3 * cp_p

    def heat(t):
        return reaction_heat(t, rx["rate_constant"], rx["activation_energy"], gas["pressure"], catalyst,
                             rx["heat_of_polymerization"])

    def h_of_slip(slip):
        return ranz_marshall_h(slip, d, rho_g, mu, lam, cp_g)

    _, p = read_appended(run / "snapshots" / f"particles_{index}.vtp")
    nx, ny, g = read_vtr(run / "snapshots" / f"grid_{index}.vtr")
    temp, pos, vel = p["temperature"], p["points"], p["velocity"]
    t_gas, u_gas = g["gas_temperature"], g["gas_velocity"]
    rows = []
    for i in range(len(temp)):
        ix = min(max(int(pos[3 * i] / bed["width"] * nx), 0), nx - 1)
        iy = min(max(int(pos[3 * i + 1] / bed["height"] * ny), 0), ny - 1)
        c = ix + nx * iy
        slip = math.hypot(u_gas[3 * c] - vel[3 * i], u_gas[3 * c + 1] - vel[3 * i + 1])
        rows.append((temp[i], t_gas[c], slip, pos[3 * i], pos[3 * i + 1]))
    print(f"{run} snapshot {index}: {len(rows)} particles, catalyst {catalyst:.3g} kg each")
    print("| T_p (K) | cell gas (K) | slip (m/s) | Re_p | h_p (W/m2/K) | tau_p (s) | T_p - T_g (K) | "
          "Q / (h_p S) (K) | x, y (mm) |")
    print("|---|---|---|---|---|---|---|---|---|")
    hottest = sorted(rows, reverse=True)[:top]
    for t, tg, slip, x, y in hottest:
        h = h_of_slip(slip)
        print(f"| {t:.2f} | {tg:.2f} | {slip:.3f} | {rho_g * d * slip / mu:.0f} | {h:.0f} | "
              f"{heat_capacity / (h * surface):.2f} | {t - tg:.1f} | {heat(t) / (h * surface):.1f} | "
              f"{x * 1e3:.0f}, {y * 1e3:.0f} |")
    # the slip at which a particle in the hottest particle's gas settles at the target: h S (T - T_g) = Q(T)
    tg = hottest[0][1]
    h_needed = heat(target) / (surface * (target - tg)) if target > tg else math.inf
    nusselt = h_needed * d / lam
    slip_needed = ((nusselt - 2.0) / re_factor) ** 2 * mu / (rho_g * d) if nusselt > 2.0 else 0.0
    below = sum(1 for r in rows if r[2] < slip_needed)
    print(f"\nto settle at {target:g} K in {tg:.2f} K gas: h_p <= {h_needed:.0f} W/m2/K (Nu {nusselt:.2f}), slip "
          f"<= {slip_needed:.4f} m/s, held for a few tau_p = {heat_capacity / (h_needed * surface):.1f} s; "
          f"particles below that slip now: {below} of {len(rows)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
