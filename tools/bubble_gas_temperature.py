#!/usr/bin/env python3
"""Gas temperature in bubbles and in the emulsion, from hotbed's grid snapshots (grid_NNNNN.vtr).

The paper (Section 4.2, Figs. 5-6) reports the bubble gas 2-3 K cooler than the emulsion's for PP.
Bubble cells: voidage > 0.8 below the bed surface (the highest row whose mean voidage is < 0.9);
emulsion cells: voidage < 0.6. Usage: tools/bubble_gas_temperature.py RUN_DIR [first_snapshot_time]
Prints, averaged over the snapshots from the given time on, the mean gas temperature of each kind.
Standard library only (reads the VTK XML appended raw format hotbed writes).
"""
import re
import struct
import sys
from pathlib import Path


def read_appended(path):
    """Every DataArray of a VTK XML file in the appended raw format hotbed writes (UInt64 block headers):
    (its XML header, {name: tuple of values}), components interleaved; an unnamed array (a .vtp's points)
    as "points"."""
    data = path.read_bytes()
    head_end = data.index(b'<AppendedData encoding="raw">')
    header = data[:head_end].decode()
    start = data.index(b"_", head_end) + 1
    arrays = {}
    for m in re.finditer(r'<DataArray type="(\w+)"(?: Name="(\w+)")?(?: NumberOfComponents="\d+")? '
                         r'format="appended" offset="(\d+)"', header):
        kind, name, off = m.group(1), m.group(2) or "points", int(m.group(3))
        code, size = {"Float64": ("d", 8), "Int32": ("i", 4), "UInt8": ("B", 1)}[kind]
        (nbytes,) = struct.unpack_from("<Q", data, start + off)
        arrays[name] = struct.unpack_from("<%d%s" % (nbytes // size, code), data, start + off + 8)
    return header, arrays


def read_vtr(path):
    """A grid snapshot: its cell counts nx, ny and its arrays (read_appended)."""
    header, arrays = read_appended(path)
    extent = [int(v) for v in re.search(r'WholeExtent="([^"]+)"', header).group(1).split()]
    return extent[1], extent[3], arrays


def main():
    run = Path(sys.argv[1])
    t0 = float(sys.argv[2]) if len(sys.argv) > 2 else 0.0
    pvd = (run / "grid.pvd").read_text()
    sums = {"bubble": [0.0, 0], "emulsion": [0.0, 0]}
    for t, f in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', pvd):
        if float(t) < t0:
            continue
        nx, ny, a = read_vtr(run / f)
        eps, temp = a["voidage"], a["gas_temperature"]
        surface = ny
        for j in range(ny):
            if sum(eps[i + nx * j] for i in range(nx)) / nx > 0.9:
                surface = j
                break
        for j in range(surface):
            for i in range(nx):
                c = i + nx * j
                kind = "bubble" if eps[c] > 0.8 else "emulsion" if eps[c] < 0.6 else None
                if kind:
                    sums[kind][0] += temp[c]
                    sums[kind][1] += 1
    for kind, (s, n) in sums.items():
        print(f"{kind:9s} gas temperature {s / n if n else float('nan'):.3f} K over {n} cell samples")
    if sums["bubble"][1] and sums["emulsion"][1]:
        print(f"emulsion - bubble: {sums['emulsion'][0] / sums['emulsion'][1] - sums['bubble'][0] / sums['bubble'][1]:.3f} K")


if __name__ == "__main__":
    main()
