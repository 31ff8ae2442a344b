#!/usr/bin/env python3
"""Mass-balance the blade of a two-path ITR case (seed 000): section CG moved forward by point masses.

The box sections of scripts/bearingless_equivalent.py --two-path put each blade section's CG at mid-chord, 25 %
of the chord behind the aerodynamic centre (the quarter chord); the real ITR blade is mass-balanced near the
quarter chord. This script reads a two-path case (bearingless_two_path.toml or stability_hover_two_path.toml),
lowers the density of the blade materials to a fraction b of their value and puts the removed mass back as
[[point_mass]] entries on mesh nodes of every blade node plane, so that for every plane
  - the mass is unchanged (the plane's share of the consistent mass, 3-point Gauss as in the hex27 mass matrix);
  - the chordwise CG is at --cg-chord (fraction of the chord from the leading edge, default 0.25);
  - the polar mass moment of inertia about the section's CG is unchanged, i.e. Table 4's radius of gyration k_m
    (--inertia-about=cg, the default; --inertia-about=pitch-axis keeps it about the section centre y = z = 0,
    about which flexbeam, tube and pitch link twist, instead):
      b/12 + g1 y1^2 + g2 y2^2 - d^2 = 1/12 (about the CG; pitch axis: without the d^2),
      g1 y1 + g2 y2 = d,  b = 1 - g1 - g2   (y, d in chords ahead of mid-chord)
    with two chordwise lattice lines y1 > y2 of the mesh (the pair that keeps the largest b is chosen).
    Keeping k_m about the pitch axis with the CG 0.25 c ahead of it leaves a quarter of that inertia about the
    CG, and the flap-torsion mode (free to turn about its CG) rises from 60 to 111 Hz non-rotating; about the CG
    it stays at 60 Hz (Table 2: 60.05; README, two-path section);
  - the flapwise (thickness) inertia is unchanged: each line's mass goes to its nodes at z = -t/2, 0, +t/2 with
    weights 1/6, 2/3, 1/6 (mean z^2 = t^2/12, the box's).
The span-wise mass distribution, and hence the flap and lag inertia about the hub, is the box's. Leading edge = +Y
(rotor3d: +Z spin moves +Y forward). The clevis (not in the aerodynamic span) is left as it is.
Node positions follow meshing/box_segment_frames.cpp (twist, sweep) and meshing/box_torque_tube.cpp (section
lattice); rotor3d lumps each point mass on the node nearest its position, tests/verification/
test_bearingless_balance.cpp checks that the mesh + point masses give the intended mass, CG and inertia.

  /usr/bin/python3 scripts/bearingless_balance.py examples/bearingless_itr/stability_hover_two_path.toml \
      > examples/bearingless_itr/stability_hover_two_path_balanced.toml
  /usr/bin/python3 scripts/bearingless_balance.py examples/bearingless_itr/bearingless_two_path.toml \
      > examples/bearingless_itr/bearingless_two_path_balanced.toml
"""
import argparse
import itertools
import math
import re
import sys
import tomllib

import numpy as np

GAUSS3 = ((-math.sqrt(0.6), 5 / 9), (0.0, 8 / 9), (math.sqrt(0.6), 5 / 9))


def quadratic(xi):  # 1D Lagrange shape functions at xi = -1, 0, 1
    return np.array([0.5 * xi * (xi - 1), 1 - xi * xi, 0.5 * xi * (xi + 1)])


def about_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def about_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def lattice_fractions(tube_segment, counts):
    """Chordwise lattice lines (2 per element + 1) of the last tube section, as fractions of its chord from
    the centre (box_torque_tube.cpp latticeLines; the blade sections are this grid scaled)."""
    w = tube_segment["tube_wall"]
    gap = 0.5 * (tube_segment["tube_size"][0] - 2 * w - tube_segment["size"][0])
    widths = [w, gap, tube_segment["size"][0], gap, w]
    total = sum(widths)
    p = [-0.5 * total]
    for width, n in zip(widths, counts):
        for _ in range(2 * n):
            p.append(p[-1] + width / (2 * n))
    return [v / total for v in p]


def line_pair(fractions, d, about_cg):
    """(b, y1, g1, y2, g2): two lines ahead of mid-chord that put the CG d chords forward with the polar
    inertia of the uniform box (1/12 in chord^2) about the pitch axis (sum g (y^2 - 1/12) = 0) or about the new
    CG (sum g (y^2 - 1/12) = d^2), largest remaining box fraction b."""
    best = None
    ahead = sorted({round(f, 12) for f in fractions if f > 1e-12}, reverse=True)
    for y1, y2 in itertools.combinations(ahead, 2):  # y1 > y2
        a = np.array([[y1, y2], [y1 * y1 - 1 / 12, y2 * y2 - 1 / 12]])
        try:
            g1, g2 = np.linalg.solve(a, [d, d * d if about_cg else 0.0])
        except np.linalg.LinAlgError:
            continue
        b = 1 - g1 - g2
        if g1 >= 0 and g2 >= 0 and b >= 0 and (best is None or b > best[0]):
            best = (b, y1, g1, y2, g2)
    if best is None:
        sys.exit(f"bearingless_balance.py: no two lattice lines give the CG {d:.3f} chords ahead of mid-chord "
                 "with the box's polar inertia (accepted: --cg-chord between about 0.23 and 0.5)")
    return best


def stations(case, blade_materials):
    """Frames and sections of the blade node planes: list of (point, rotation, chord, thickness) per lattice
    station and, per blade element, its three station indices and its segment's density."""
    segs = case["mesh"]["segment"]
    origin_x = case["mesh"].get("origin", [0.0])[0]
    start = np.array([origin_x, 0.0, 0.0])
    sweep = np.eye(3)
    theta_base = 0.0
    frames, sections, elements = [], [], []
    tubes = sum(1 for g in segs if "tube_size" in g)
    for s, g in enumerate(segs):
        deg = math.pi / 180
        sweep = sweep @ about_z(g.get("sweep_deg", 0.0) * deg)
        pre, tw, L, n = g.get("pretwist_deg", 0.0) * deg, g.get("twist_deg", 0.0) * deg, g["length"], g["elements"]
        if s == 0:
            frames.append((start.copy(), sweep @ about_x(theta_base + pre)))
            sections.append(tuple(g["size"]))
        else:
            frames[-1] = (start.copy(), sweep @ about_x(theta_base + 0.5 * pre))
            if s != tubes:  # interface station: mean of the two sections (box_torque_tube.cpp)
                prev = segs[s - 1]["size"]
                sections[-1] = (0.5 * (prev[0] + g["size"][0]), 0.5 * (prev[1] + g["size"][1]))
        first = len(frames) - 1
        for i in range(1, 2 * n + 1):
            xi = L * i / (2 * n)
            frames.append((start + sweep @ np.array([xi, 0.0, 0.0]), sweep @ about_x(theta_base + pre + tw * xi / L)))
            sections.append(tuple(g["size"]))
        if g["material"] in blade_materials:
            if s < tubes:
                sys.exit(f"bearingless_balance.py: material '{g['material']}' is in a torque-tube segment")
            for e in range(n):
                elements.append((first + 2 * e, first + 2 * e + 1, first + 2 * e + 2, g["material"], L / n))
        start = start + sweep @ np.array([L, 0.0, 0.0])
        theta_base += pre + tw
    return frames, sections, elements


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("case")
    ap.add_argument("--cg-chord", type=float, default=0.25, help="section CG, fraction of the chord from the LE")
    ap.add_argument("--inertia-about", choices=("cg", "pitch-axis"), default="cg",
                    help="keep the box's polar inertia (Table 4 k_m) about the new CG or about the pitch axis")
    ap.add_argument("--static-load-steps", type=int, default=0,
                    help="override [static] load_steps (the balanced stability case's centrifugal start needs more)")
    ap.add_argument("--materials", default="", help="comma list (default: the [[material]]s named blade*)")
    args = ap.parse_args()
    text = open(args.case).read()
    case = tomllib.loads(text)
    density = {m["name"]: m["density"] for m in case["material"]}
    blade = [s for s in args.materials.split(",") if s] or [n for n in density if n.startswith("blade")]
    for name in blade:
        if name not in density:
            sys.exit(f"bearingless_balance.py: no [[material]] named '{name}'")
    segs = case["mesh"]["segment"]
    tubes = [g for g in segs if "tube_size" in g]
    if not tubes:
        sys.exit("bearingless_balance.py: needs a two-path case ([[mesh.segment]] tube_size)")
    counts_y = [case["mesh"]["tube_elements"][0], case["mesh"]["tube_elements"][1], case["mesh"]["elements"][1],
                case["mesh"]["tube_elements"][1], case["mesh"]["tube_elements"][0]]
    fractions = lattice_fractions(tubes[-1], counts_y)
    d = 0.5 - args.cg_chord
    b, y1, g1, y2, g2 = line_pair(fractions, d, args.inertia_about == "cg")

    frames, sections, elements = stations(case, blade)
    # Plane weights (kg) of the removed mass: (1 - b) rho int N_k c t dx, 3-point Gauss as the hex27 mass matrix.
    plane_mass = {}
    for i0, i1, i2, material, le in elements:
        c = np.array([sections[i][0] for i in (i0, i1, i2)])
        t = np.array([sections[i][1] for i in (i0, i1, i2)])
        for xi, w in GAUSS3:
            n = quadratic(xi)
            area = (n @ c) * (n @ t)
            for k, i in enumerate((i0, i1, i2)):
                plane_mass[i] = plane_mass.get(i, 0.0) + (1 - b) * density[material] * w * n[k] * area * 0.5 * le
    total = sum(plane_mass.values())

    out = []
    out.append(f"# GENERATED by scripts/bearingless_balance.py from {args.case} (--cg-chord={args.cg_chord} --inertia-about={args.inertia_about}"
               f"{' --static-load-steps=' + str(args.static_load_steps) if args.static_load_steps else ''}): the blade\n"
               f"# materials ({', '.join(blade)}) keep {b:.4f} of their density; the rest ({total:.5f} kg) is in the\n"
               f"# [[point_mass]] entries at the end, on the chordwise lattice lines {y1:.4f} c ({g1 / (1 - b):.4f} of it)\n"
               f"# and {y2:.4f} c ({g2 / (1 - b):.4f}) ahead of mid-chord, z = -t/2, 0, t/2 (1/6, 2/3, 1/6): every blade\n"
               f"# node plane keeps its mass, its polar inertia about {'its CG' if args.inertia_about == 'cg' else 'the pitch axis'} (Table 4 k_m) and its flapwise\n"
               f"# inertia, and has its CG at {args.cg_chord:.3f} c from the leading edge (the box: 0.5 c). Do not edit:\n"
               f"# rerun the script. See examples/bearingless_itr/README.md (two-path section).\n")
    # The source's STATUS note describes the unbalanced model (its torsion flutter): not carried over.
    text = re.sub(r"# STATUS:.*?see README\.\n", "", text, flags=re.S)
    in_material, in_static, name = False, False, None
    for line in text.splitlines():
        if line.startswith("[[material]]"):
            in_material, name = True, None
        elif line.startswith("["):
            in_material = False
        if line.startswith("["):
            in_static = line.strip() == "[static]"
        if in_static and args.static_load_steps > 0 and re.match(r"\s*load_steps\s*=", line):
            line = (f"load_steps = {args.static_load_steps}   # bearingless_balance.py --static-load-steps: the balanced "
                    "blade's centrifugal start failed with 40 (8 step cuts used up at load factor 0.11)")
        m = re.match(r'\s*name\s*=\s*"([^"]+)"', line)
        if in_material and m:
            name = m.group(1)
        m = re.match(r"(\s*density\s*=\s*)([0-9.eE+-]+)(.*)", line)
        if in_material and m and name in blade:
            line = f"{m.group(1)}{density[name] * b:.6g}{m.group(3)}   # balanced: x {b:.4f} of {density[name]:g}"
        if line.startswith("title = "):
            line = line.rstrip()[:-1] + ', blade mass-balanced"' if line.rstrip().endswith('"') else line
        out.append(line)
    out.append("")
    out.append(f"# Leading-edge balance ({len(plane_mass)} blade node planes x 6 nodes): mass in kg, position in m.")
    for i in sorted(plane_mass):
        point, rotation = frames[i]
        chord, thick = sections[i]
        for y, g in ((y1, g1), (y2, g2)):
            for z, wz in ((-0.5, 1 / 6), (0.0, 2 / 3), (0.5, 1 / 6)):
                p = point + rotation @ np.array([0.0, y * chord, z * thick])
                mass = plane_mass[i] * g / (1 - b) * wz
                out.append(f"[[point_mass]]\nmass = {mass:.8g}\nposition = [{p[0]:.8f}, {p[1]:.8f}, {p[2]:.8f}]")
    print("\n".join(out))


if __name__ == "__main__":
    main()
