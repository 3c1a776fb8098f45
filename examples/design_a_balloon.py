"""Design a balloon from a target profile, look at it and write what a laser cutter takes.

Run from any folder (``python design_a_balloon.py [OUT_DIR]``); the tests run it.  It uses the study's
tables as shipped with the package, so it needs nothing of the repository.
"""

import sys
from pathlib import Path

import kirigami as kg

out = Path(sys.argv[1] if len(sys.argv) > 1 else "balloon_example")
out.mkdir(parents=True, exist_ok=True)

# 1. a target: the half-profile r(z) of a bottle, in mm (a CSV with columns r, z)
target = out / "bottle.csv"
target.write_text("r,z\n40,0\n47,40\n49,80\n43,120\n36,150\n")

# 2. the design: kind, rows and cells around are chosen from what the tables can reach
balloon = kg.design_balloon(target, methods="nelder-mead,lbfgsb-multistart")
print(balloon)                         # BalloonDesign('bottle', axisymmetric, 9 rows x 18 cells, objective ... mm)
for note in balloon.request.notes:     # the choices made for us
    print("note:", note)
print(balloon.table[["H_mm", "delta1_over_L", "eps_z", "eps_phi", "r_mm", "z_mm"]].round(3))

# 3. what to look at and what to cut
balloon.write_cut_file(out / "sheet.svg")          # the laser-cut sheet
balloon.write_shape(out / "bottle.stl")            # the predicted inflated shape, for a mould or a slicer
balloon.figure().savefig(out / "bottle.png")       # target against prediction, and the rows
balloon.save(out / "bottle")                       # every file of `kirigami design`
print("written:", sorted(p.name for p in out.iterdir()))
