"""The inflation stage (rules ``inflation``, ``inflation_figure``, ``inflation_movie``): every design along its
load path, from the deflated cylinder to its design pressure.  The data rule is here; the figure and the
movie are in :mod:`kirigami.pipeline.inflation_figures` (an ``inflation`` job loads no plotting library).

* ``inflation`` (data, one job for every design: a few seconds): each design's shape at each recorded
  pressure of the load-path tables, ``designs/<name>/shape_P<kPa>.vtp``
  (:func:`kirigami.pipeline.plan.pressure_label`), the rows' strains and the drawn lines at those
  pressures and at 0 (``inflation_rows.csv``, ``inflation_lines.csv``) and ``inflation.json`` (measures per
  pressure, the pressures that could not be evaluated and why, the shape at the design pressure against the
  design's own ``shape.vtp``).  A design the load path cannot follow gets empty shapes and its reason.
* ``inflation_figure``: ``figures/<name>_inflation.png/.pdf`` from those files.
* ``inflation_movie``: ``figures/<name>_inflation.gif``, ``inflation.frames`` frames evenly spaced in
  pressure from 0 to the design pressure; frames between recorded pressures read the tables interpolated
  in ``Pbar`` (:mod:`kirigami.inputs.pressure_tables`).  The forward models are evaluated here (a few ms a
  frame, no FE and no optimiser); the drawing is :func:`kirigami.plots.inflation.movie_frames`.

What ``inflation.smk`` asks at parse time (the designs, their shapes' file names, the section's checks) is
in :mod:`kirigami.pipeline.plan`, which imports none of the libraries this stage draws with.
"""

from __future__ import annotations

import json
import logging
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pyvista as pv

from kirigami.design.inflation import InflationDesign, InflationError, PathTables, measures, shape_distance, state_at
from kirigami.design.summary import table_record
from kirigami.files import write_csv, write_json
from kirigami.pipeline.design import save_polydata
from kirigami.pipeline.plan import InflationConfigError, inflation_designs, recorded_fractions

log = logging.getLogger("kirigami")

#: the config sections the designs' forward models read along the inflation (rule ``inflation``; the figure
#: and the movie read ``inflation`` besides)
DATA_SECTIONS = ("geometry", "load", "ring", "elastomer", "removal", "balloons", "designs")


# --------------------------------------------------------------------------- the rules


def read_tables(cfg: dict, cell_path, ring_path) -> PathTables:
    """The load-path tables, checked against the config's load path (``load.path_fractions`` x ``Pbar``)."""
    tables = PathTables.read(cell_path, ring_path)
    want = np.array(recorded_fractions(cfg)) * cfg["load"]["Pbar_N_per_mm"]
    have = tables.pressures()
    if have.shape != want.shape or not np.allclose(have, want, rtol=1e-9, atol=0):
        raise InflationConfigError(f"the load-path table {cell_path} records Pbar = {have.tolist()} N/mm, not "
                                   f"load.path_fractions x load.Pbar_N_per_mm = {want.tolist()} (rerun the sweeps)")
    return tables


def read_design(cfg: dict, name: str, design_csv) -> InflationDesign:
    """Design ``name`` (its kind and cells around from the config, :func:`inflation_designs`) from its rows."""
    spec = inflation_designs(cfg)[name]
    return InflationDesign.read(name, spec["kind"], design_csv, spec["n_phi"], cfg["load"]["Pbar_N_per_mm"], cfg)


def _lines_frame(state, rows: bool = False) -> pd.DataFrame:
    """The state's lines (``line``, ``point``, ``x, y, z, radius``) or rows, keyed by its pressure."""
    if rows:
        frame = state.rows.reset_index(names="row")
    else:
        frame = pd.concat([pd.DataFrame({"line": key, "point": np.arange(len(a)), "x_mm": a[:, 0], "y_mm": a[:, 1],
                                         "z_mm": a[:, 2], "radius_mm": a[:, 3]}) for key, a in state.lines.items()])
    frame.insert(0, "load_fraction", state.fraction)
    frame.insert(0, "P_kPa", state.P_kPa)
    frame.insert(0, "Pbar_N_per_mm", state.Pbar)
    return frame


def recorded_states(design: InflationDesign, tables: PathTables, shape_paths: list) -> tuple[list, list[dict]]:
    """The deflated state and the states at the recorded pressures, each shape written to its file of
    ``shape_paths`` (an empty one where the tables have no data there); the states and one entry per pressure."""
    states, entries = [state_at(design, tables, 0.0)], []
    for Pbar, path in zip(tables.pressures(), shape_paths):
        entry = {"Pbar_N_per_mm": float(Pbar), "P_kPa": design.P_kPa(Pbar), "load_fraction": float(Pbar / design.Pbar),
                 "file": Path(path).name}
        try:
            state = state_at(design, tables, float(Pbar))
        except InflationError as e:
            log.warning("%s", e)
            save_polydata(pv.PolyData(), path)
            entries.append({**entry, "evaluated": False, "reason": str(e)})
            continue
        save_polydata(state.shape, path)
        states.append(state)
        entries.append({**entry, "evaluated": True, "measures": measures(state)})
    return states, entries


def design_inflation(cfg: dict, name: str, tables: PathTables, inputs: dict, outputs: dict) -> dict:
    """One design along its load path: ``inputs`` its ``design`` (csv) and ``shape`` (vtp), ``outputs`` its
    ``shapes``, ``rows``, ``lines`` and ``record`` files; the record (also written)."""
    t0 = time.perf_counter()
    record = {"name": name, **inflation_designs(cfg)[name],
              "tables": {"cell": table_record(tables.cell_path), "ring": table_record(tables.ring_path)}}
    try:
        design = read_design(cfg, name, inputs["design"])
    except InflationError as e:  # a design the load path cannot follow: said so, no shape invented
        log.warning("%s", e)
        for path in outputs["shapes"]:
            save_polydata(pv.PolyData(), path)
        for key in ("rows", "lines"):
            write_csv(outputs[key], pd.DataFrame(columns=["Pbar_N_per_mm", "P_kPa", "load_fraction"]))
        record.update(evaluated=False, reason=str(e), pressures=[])
        write_json(outputs["record"], record)
        return record
    states, entries = recorded_states(design, tables, outputs["shapes"])
    write_csv(outputs["rows"], pd.concat([_lines_frame(s, rows=True) for s in states], ignore_index=True))
    write_csv(outputs["lines"], pd.concat([_lines_frame(s) for s in states], ignore_index=True))
    last = states[-1] if np.isclose(states[-1].fraction, 1.0, rtol=0, atol=1e-9) else None
    check = shape_distance(last.shape, pv.read(inputs["shape"])) if last is not None else None
    record.update({
        "evaluated": True, "R_mm": design.R, "design_Pbar_N_per_mm": design.Pbar,
        "design_P_kPa": design.P_kPa(design.Pbar), "deflated": {"P_kPa": 0.0, "measures": measures(states[0])},
        "pressures": entries, "design_pressure_shape_vs_shape_vtp_mm": check,
        "method": "the rows of design.csv (H, delta1, row kind, strips, removed cells fixed); their strains from "
                  "the load-path tables at each pressure (linear in Pbar between recorded ones), the design's "
                  "forward model (kirigami.design.inflation)",
        "wall_time_s": time.perf_counter() - t0})
    write_json(outputs["record"], record)
    log.info("inflation %s: %d of %d recorded pressures evaluated; at the design pressure the shape is %s mm from "
             "shape.vtp", name, sum(e["evaluated"] for e in entries), len(entries), check)
    return record


def inflation(smk) -> None:
    """Rule ``inflation``: every design of ``params.names`` along its load path (:func:`design_inflation`)."""
    cfg = smk.params.cfg
    tables = read_tables(cfg, smk.input.cell_path, smk.input.ring_path)
    for k, name in enumerate(smk.params.names):
        shapes = [p for p in smk.output.shapes if Path(p).parent.name == name]
        design_inflation(cfg, name, tables, {"design": smk.input.design[k], "shape": smk.input.shape[k]},
                         {"shapes": shapes, "rows": smk.output.rows[k], "lines": smk.output.lines[k],
                          "record": smk.output.record[k]})
