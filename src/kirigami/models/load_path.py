"""The load-path tables: a sweep's converged states at the recorded fractions of ``Pbar``.

A sweep point's record holds its load path (:func:`kirigami.models.cell.inflate_state`), and the steps
that landed on a fraction of ``load.path_fractions`` are marked ``stop``.  The path table has one line per
point and recorded pressure ``Pbar_k = f_k Pbar``: the point's keys, ``Pbar_N_per_mm``, ``load_fraction``,
the quantities, and ``converged``.  A pressure the ramp did not reach (it failed on the way) gets
``converged = false`` and empty quantities, so every point has a line at every pressure.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

#: two recorded pressures closer than this fraction of Pbar are the same stop
SAME_STOP = 1e-9


def point_path(record: dict, keys: tuple[str, ...], values: tuple[str, ...], fractions, Pbar: float) -> list[dict]:
    """The lines of one point's record at each of ``fractions`` (of ``Pbar``)."""
    stops = [s for s in record.get("path") or [] if s.get("stop")]
    out = []
    for f in sorted(set(float(x) for x in fractions) | {1.0}):
        line = {k: record[k] for k in keys}
        line.update(Pbar_N_per_mm=f * Pbar, load_fraction=f)
        hit = [s for s in stops if abs(s["Pbar_N_per_mm"] - f * Pbar) <= SAME_STOP * Pbar]
        reached = bool(hit) and (f < 1.0 or bool(record.get("converged")))
        line.update({v: (hit[0][v] if reached else np.nan) for v in values})
        line["converged"] = reached
        out.append(line)
    return out


def path_table(records: list[dict], keys: tuple[str, ...], values: tuple[str, ...], fractions, Pbar: float) -> pd.DataFrame:
    """The load-path table of a sweep (see the module), sorted by the keys and then the pressure."""
    lines = [line for r in records for line in point_path(r, keys, values, fractions, Pbar)]
    return pd.DataFrame(lines).sort_values([*keys, "Pbar_N_per_mm"]).reset_index(drop=True)
