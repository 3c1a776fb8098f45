"""Make the design targets jar.csv and hook.csv (deterministic; run from anywhere).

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
HOOK_STRAIGHT = 140.0                     # straight shank, mm
HOOK_RADIUS = 70.0                        # radius of the curl, mm
HOOK_TURN = math.pi                       # the curl turns by 180 degrees (a cane / J hook)
HOOK_STEP = 2.5                           # spacing of the points along the path, mm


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
    print(f"jar: {len(j)} points, height {j[-1, 1]:g} mm; hook: {len(h)} points, length {length:.2f} mm")
