"""Make the design targets jar.csv, hook.csv, squash.csv, calabash.csv and the examples of targets from real
sources, vase.svg (a drawn outline) and bottle_scan.csv (a dense digitised profile) (deterministic; run from
anywhere).

    python resources/targets/make_targets.py [OUT_DIR]     # default: this folder

The paper's exact targets are not published: these are shapes with the
features it describes, sized so the designs of DESIGN.md section 6 can reach
them (see README.md in this folder for the numbers).  Lengths in mm.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from scipy.interpolate import PchipInterpolator

HERE = Path(__file__).resolve().parent
L = 12.0                                  # cell width, mm

# --- jar: 25 cells around, 10 rows -------------------------------------------------------------
N_PHI_JAR = 25
R = N_PHI_JAR * L / (2 * math.pi)         # 47.75 mm, the rolled sheet's radius
#   (z mm, r / R): base, wider belly, narrower neck, flared lip
JAR_KNOTS = [(0.0, 1.12), (20.0, 1.22), (50.0, 1.36), (75.0, 1.32), (98.0, 1.12),
             (112.0, 1.06), (126.0, 1.08), (140.0, 1.18)]
JAR_POINTS = 57                           # every 2.5 mm

# --- hook: 8 cells around, 50 rows of H = 6 mm ---------------------------------------------------
HOOK_STRAIGHT = 85.0                      # straight shank, mm (50 rows laid along the hook reach 349-375 mm)
HOOK_RADIUS = 105.0                       # radius of the curl, mm
HOOK_TURN = 5 * math.pi / 6                # the curl turns by 150 degrees (a J hook)
HOOK_STEP = 2.5                           # spacing of the points along the path, mm


# --- squash: 16 cells around, 16 bulb rows (Eq. 1 + strips) and 23 neck rows (Eq. 4 + removed cells) ----
N_PHI_SQUASH = 16
R16 = N_PHI_SQUASH * L / (2 * math.pi)    # 30.56 mm
#   bulb (z mm, r / R): a wide egg, about twice R at its widest (beyond the kirigami's ~1.45 R)
SQUASH_BULB_KNOTS = [(0.0, 1.35), (18.0, 1.72), (42.0, 1.95), (66.0, 1.92), (92.0, 1.62), (114.0, 1.25),
                     (130.0, 1.05)]
SQUASH_BULB_POINTS = 53                   # every 2.5 mm
SQUASH_NECK_STRAIGHT = 25.0               # straight part of the neck above the bulb, mm
SQUASH_NECK_RADIUS = 120.0                # radius of the neck's bend, mm (a row of 7.3 mm turns 0.061 rad)
SQUASH_NECK_ARC = 130.0                   # arc length of the bend, mm (turns 1.083 rad = 62 deg towards +x)
SQUASH_NECK_R = 1.03                      # tube radius of the neck / R (rows of H/L = 0.5)
SQUASH_TIP_R = 1.45                       # tube radius at the neck's tip / R: the bulge
SQUASH_TIP_LENGTH = 28.0                  # the bulge grows over the last 28 mm of the neck
SQUASH_STEP = 2.5

# --- calabash: 16 cells around, 20 rows (Eq. 1 + strips) ----------------------------------------------
N_Z_CALABASH = 20
#   (z mm, r / R): lower bulb (1.9 R, strips), waist (1.15 R), upper bulb (1.55 R, strips), top
CALABASH_KNOTS = [(0.0, 1.40), (22.0, 1.78), (48.0, 1.90), (76.0, 1.62), (102.0, 1.15), (120.0, 1.18),
                  (146.0, 1.55), (166.0, 1.52), (186.0, 1.25), (200.0, 1.10)]
CALABASH_POINTS = 81                      # every 2.5 mm

# --- vase.svg: a drawn half silhouette (as Inkscape writes it: relative Beziers and an arc), 25 cells around ------
#   in mm (1 user unit = 1 mm); the axis is the dashed vertical line at x = VASE_AXIS, the base at y = VASE_BASE
VASE_AXIS, VASE_BASE = 20.0, 180.0
VASE_SIDE = ("m 75,180 c 6,-15 8,-35 8,-45 s -12,-45 -12,-65 c 0,-15 4,-30 6,-36 a 30,30 0 0 1 2,-4")

# --- bottle_scan.csv: a dense digitised profile with a scan's jitter, 25 cells around -----------------------------
SCAN_HEIGHT = 150.0                       # mm
SCAN_STEP = 0.02                          # a point every 0.02 mm: 7501 points
SCAN_R0, SCAN_AMPLITUDE, SCAN_WAVE = 57.0, 5.0, 20.0   # r = 57 + 5 sin(z / 20) mm
#   jitter: two fast incommensurate waves (deterministic, no random numbers), up to 0.03 mm
SCAN_JITTER = [(0.018, 7.31, 0.0), (0.012, 19.77, 1.3)]  # (amplitude mm, wavenumber 1/mm, phase)

# --- two_shape_cylinder.csv / two_shape_barrel.csv: one balloon, two shapes (issue 17), 25 cells around ---------
#   at P_A = 1.6 kPa (Pbar / 4) a straight cylinder; at P_B = 6.4 kPa a barrel.  Sized inside the spread of the
#   cell table's load paths (README.md): cells of one eps_phi(P_A) reach eps_phi(P_B) over a band of ~0.05.
TWO_SHAPE_A_R = 1.075                     # r / R of the cylinder at P_A
TWO_SHAPE_A_HEIGHT = 175.0                # mm
TWO_SHAPE_B_R = (1.23, 1.29)              # r / R of the barrel at P_B: at its ends, at its belly
TWO_SHAPE_B_HEIGHT = 187.0                # mm
TWO_SHAPE_POINTS = 41


def two_shape() -> tuple[np.ndarray, np.ndarray]:
    """``(cylinder, barrel)``: the ``(r, z)`` profiles at ``P_A`` and ``P_B``."""
    za = np.linspace(0.0, TWO_SHAPE_A_HEIGHT, TWO_SHAPE_POINTS)
    zb = np.linspace(0.0, TWO_SHAPE_B_HEIGHT, TWO_SHAPE_POINTS)
    lo, hi = TWO_SHAPE_B_R
    rb = R * (lo + (hi - lo) * np.sin(np.pi * zb / TWO_SHAPE_B_HEIGHT))
    return np.column_stack([np.full_like(za, R * TWO_SHAPE_A_R), za]), np.column_stack([rb, zb])


def _smoothstep(t):
    t = np.clip(t, 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def squash() -> tuple[np.ndarray, np.ndarray]:
    """``(bulb, neck)``: bulb rows ``(x = 0, z, r)`` and neck rows ``(x, z, r)`` in the balloon's frame."""
    z, rr = np.array(SQUASH_BULB_KNOTS).T
    zs = np.linspace(0.0, z[-1], SQUASH_BULB_POINTS)
    bulb = np.column_stack([np.zeros_like(zs), zs, PchipInterpolator(z, rr * R16)(zs)])
    z0 = z[-1]
    n_s = round(SQUASH_NECK_STRAIGHT / SQUASH_STEP)
    s_straight = np.linspace(0.0, SQUASH_NECK_STRAIGHT, n_s + 1)
    n_c = round(SQUASH_NECK_ARC / SQUASH_STEP)
    t = np.linspace(0.0, SQUASH_NECK_ARC / SQUASH_NECK_RADIUS, n_c + 1)[1:]
    x = np.r_[np.zeros_like(s_straight), SQUASH_NECK_RADIUS * (1 - np.cos(t))]
    zz = np.r_[z0 + s_straight, z0 + SQUASH_NECK_STRAIGHT + SQUASH_NECK_RADIUS * np.sin(t)]
    s = np.r_[s_straight, SQUASH_NECK_STRAIGHT + SQUASH_NECK_RADIUS * t]
    total = s[-1]
    r = R16 * (SQUASH_NECK_R + (SQUASH_TIP_R - SQUASH_NECK_R)
               * _smoothstep((s - (total - SQUASH_TIP_LENGTH)) / SQUASH_TIP_LENGTH))
    return bulb, np.column_stack([x, zz, r])


def calabash() -> np.ndarray:
    z, rr = np.array(CALABASH_KNOTS).T
    zs = np.linspace(0.0, z[-1], CALABASH_POINTS)
    return np.column_stack([PchipInterpolator(z, rr * R16)(zs), zs])


def jar() -> np.ndarray:
    z, rr = np.array(JAR_KNOTS).T
    zs = np.linspace(0.0, z[-1], JAR_POINTS)
    return np.column_stack([PchipInterpolator(z, rr * R)(zs), zs])


def hook() -> np.ndarray:
    n_s = round(HOOK_STRAIGHT / HOOK_STEP)
    shank = np.column_stack([np.zeros(n_s + 1), np.linspace(0.0, HOOK_STRAIGHT, n_s + 1)])
    n_c = round(HOOK_RADIUS * HOOK_TURN / HOOK_STEP)
    t = np.linspace(0.0, HOOK_TURN, n_c + 1)[1:]
    # curl towards +x: centre at (HOOK_RADIUS, HOOK_STRAIGHT)
    curl = np.column_stack([HOOK_RADIUS * (1 - np.cos(t)), HOOK_STRAIGHT + HOOK_RADIUS * np.sin(t)])
    return np.vstack([shank, curl])


def bottle_scan() -> np.ndarray:
    """``(r, z)`` of the digitised bottle: the smooth profile plus the jitter, the base and top exact."""
    z = np.linspace(0.0, SCAN_HEIGHT, round(SCAN_HEIGHT / SCAN_STEP) + 1)
    jitter = sum(a * np.sin(k * z + p) for a, k, p in SCAN_JITTER)
    jitter[[0, -1]] = 0.0
    return np.column_stack([SCAN_R0 + SCAN_AMPLITUDE * np.sin(z / SCAN_WAVE) + jitter, z])


def vase_svg() -> str:
    """The drawing of the vase: a dashed axis and one half of the silhouette, in mm."""
    return "\n".join([
        '<?xml version="1.0" encoding="UTF-8"?>',
        "<!-- Target of the vase (axisymmetric, Eq. 1), drawn: one half of the silhouette. Made by make_targets.py",
        "     in this folder. 1 user unit = 1 mm (width 120mm over the viewBox's 120); the dashed vertical line",
        f"     is the axis (x = {VASE_AXIS:g}); the base is the outline's lowest point (y = {VASE_BASE:g}). The side is",
        "     written as Inkscape does: relative commands, cubic Beziers (c, s) and an arc (a). r from 51 to 63 mm,",
        "     height 150 mm: n_phi = 25 (R = 47.75 mm), 10 rows. -->",
        '<svg xmlns="http://www.w3.org/2000/svg" width="120mm" height="200mm" viewBox="0 0 120 200">',
        f'  <path id="axis" d="M {VASE_AXIS:g},{VASE_BASE + 15:g} V 15" style="fill:none;stroke:#888;stroke-dasharray:4,2"/>',
        '  <g id="layer1" transform="translate(0,0)">',
        f'    <path id="vase" d="{VASE_SIDE}" style="fill:none;stroke:#000;stroke-width:0.5"/>',
        "  </g>",
        "</svg>", ""])


def write(path: Path, cols: str, pts: np.ndarray, note: list[str]) -> None:
    lines = [f"# {s}" for s in note] + [cols] + [f"{a:.4f},{b:.4f}" for a, b in pts]
    path.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else HERE
    out.mkdir(parents=True, exist_ok=True)
    j = jar()
    write(out / "jar.csv", "r,z", j, [
        "Target profile of the jar (axisymmetric, Eq. 1), mm. Made by make_targets.py in this folder:",
        f"monotone cubic (PCHIP) through (z, r/R) = {JAR_KNOTS},",
        f"R = n_phi L / (2 pi) = {R:.4f} mm (n_phi = {N_PHI_JAR}, L = {L:g} mm); base, belly, neck, lip.",
        f"Height {j[-1, 1]:g} mm, r/R in [{j[:, 0].min() / R:.3f}, {j[:, 0].max() / R:.3f}]."])
    h = hook()
    length = float(np.sum(np.hypot(*np.diff(h, axis=0).T)))
    write(out / "hook.csv", "x,z", h, [
        "Target centre line of the hook (planar path, Eq. 4), mm. Made by make_targets.py in this folder:",
        f"a straight shank of {HOOK_STRAIGHT:g} mm along z from (0, 0), then a circular curl of radius "
        f"{HOOK_RADIUS:g} mm turning {math.degrees(HOOK_TURN):g} deg towards +x.",
        f"Length {length:.2f} mm; curvature of the curl 1/{HOOK_RADIUS:g} mm (a row of h = 8 mm turns "
        f"{8 / HOOK_RADIUS:.3f} rad)."])
    bulb, neck = squash()
    lines = ["# " + x for x in [
        "Target of the squash (Eq. 1 bulb + Eq. 4 neck, then removal), mm. Made by make_targets.py in this folder.",
        "part = bulb: the axisymmetric bulb's profile (x = 0, z, r), z from 0 (base) to the bulb's top;",
        "part = neck: the neck's planar centre line (x, z) in the same frame, from the bulb's top centre",
        "(0, z_top of the bulb), with the tube radius r wanted there.",
        f"Bulb: PCHIP through (z, r/R) = {SQUASH_BULB_KNOTS}, R = {R16:.4f} mm (n_phi = {N_PHI_SQUASH});",
        f"widest {bulb[:, 2].max() / R16:.3f} R: beyond the kirigami alone, strips must be removed.",
        f"Neck: straight {SQUASH_NECK_STRAIGHT:g} mm, then an arc of radius {SQUASH_NECK_RADIUS:g} mm and length "
        f"{SQUASH_NECK_ARC:g} mm towards +x;",
        f"tube radius {SQUASH_NECK_R:g} R, growing smoothly (smoothstep) to {SQUASH_TIP_R:g} R over the last "
        f"{SQUASH_TIP_LENGTH:g} mm (the bulge at the tip: removed cells).",
        "Rows: 16 bulb rows, 23 neck rows of H/L = 0.5, 16 cells around (P = 10 kPa)."]]
    lines += ["part,x,z,r"] + [f"bulb,{a:.4f},{b:.4f},{c:.4f}" for a, b, c in bulb]
    lines += [f"neck,{a:.4f},{b:.4f},{c:.4f}" for a, b, c in neck]
    (out / "squash.csv").write_text("\n".join(lines) + "\n")
    c = calabash()
    write(out / "calabash.csv", "r,z", c, [
        "Target profile of the calabash (axisymmetric, Eq. 1 + strip removal), mm. Made by make_targets.py:",
        f"PCHIP through (z, r/R) = {CALABASH_KNOTS},",
        f"R = {R16:.4f} mm; n_phi = {N_PHI_SQUASH} cells around, n_z = {N_Z_CALABASH} rows (P = 10 kPa).",
        f"Two bulbs ({c[:, 0].max() / R16:.2f} R and 1.55 R, both beyond the kirigami's ~1.45 R) and a waist "
        f"(1.15 R); height {c[-1, 1]:g} mm."])
    (out / "vase.svg").write_text(vase_svg())
    b = bottle_scan()
    write(out / "bottle_scan.csv", "r,z", b, [
        "Target profile of a bottle as a digitiser or scanner writes it (axisymmetric, Eq. 1), mm. Made by",
        f"make_targets.py in this folder: r = {SCAN_R0:g} + {SCAN_AMPLITUDE:g} sin(z / {SCAN_WAVE:g}), a point every "
        f"{SCAN_STEP:g} mm ({len(b)} points),",
        f"plus a scan's jitter sum a sin(k z + p), (a mm, k 1/mm, p) = {SCAN_JITTER} (0 at base and top).",
        f"Height {SCAN_HEIGHT:g} mm, r/R in [{b[:, 0].min() / R:.3f}, {b[:, 0].max() / R:.3f}] at n_phi = {N_PHI_JAR} "
        "(R = 47.75 mm); 10 rows. Read, it is simplified to targets.tolerance_mm (summary.json: target.preparation)."])
    cyl, barrel = two_shape()
    write(out / "two_shape_cylinder.csv", "r,z", cyl, [
        "Target A of the two-shape design (issue 17): the balloon at P_A = 1.6 kPa (n_phi = 25), mm.",
        f"A straight cylinder r = {TWO_SHAPE_A_R:g} R, R = {R:.4f} mm, height {TWO_SHAPE_A_HEIGHT:g} mm. "
        "Made by make_targets.py in this folder."])
    write(out / "two_shape_barrel.csv", "r,z", barrel, [
        "Target B of the two-shape design (issue 17): the same balloon at P_B = 6.4 kPa, mm.",
        f"A barrel r = R ({TWO_SHAPE_B_R[0]:g} + {TWO_SHAPE_B_R[1] - TWO_SHAPE_B_R[0]:g} sin(pi z / "
        f"{TWO_SHAPE_B_HEIGHT:g})), R = {R:.4f} mm, height {TWO_SHAPE_B_HEIGHT:g} mm. Made by make_targets.py."])
    print(f"jar: {len(j)} points, height {j[-1, 1]:g} mm; hook: {len(h)} points, length {length:.2f} mm; "
          f"bottle_scan: {len(b)} points")
