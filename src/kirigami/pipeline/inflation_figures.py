"""The inflation stage's figure and movie (rules ``inflation_figure``, ``inflation_movie``), from the files of
the data rule ``inflation`` (:mod:`kirigami.pipeline.inflation`) and the load-path tables.

* ``inflation_figure``: ``figures/<name>_inflation.png/.pdf``, the design's shapes at
  ``inflation.figure_fractions`` of its pressure;
* ``inflation_movie``: ``figures/<name>_inflation.gif``, ``inflation.frames`` frames evenly spaced in
  pressure from 0 to the design pressure (:func:`kirigami.plots.inflation.movie_frames` draws them).
"""

from __future__ import annotations

import json
import logging
import time
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pandas as pd

from kirigami.design.inflation import InflationDesign, InflationError, PathTables, frame_pressures, state_at
from kirigami.files import atomic_path
from kirigami.geometry.cut_file import read_cut_file
from kirigami.inputs.targets import load_design_target
from kirigami.pipeline.figure_files import save_figure
from kirigami.pipeline.inflation import read_design, read_tables
from kirigami.plots import inflation as fig_inflation

log = logging.getLogger("kirigami")


def inflation_figure(smk) -> None:
    """Rule ``inflation_figure``: ``<name>_inflation.png/.pdf`` from the lines and record of rule ``inflation``."""
    record = json.loads(Path(smk.input.record).read_text())
    tpath = record.get("target")
    target = load_design_target(tpath, record["kind"]) if tpath and Path(tpath).is_file() else None
    fig = fig_inflation.plot_inflation(smk.wildcards.name, pd.read_csv(smk.input.lines), record, target,
                                       smk.params.cfg["inflation"]["figure_fractions"])
    save_figure(fig, smk.output.png, smk.output.pdf)


def movie_states(design: InflationDesign, tables: PathTables, frames: int) -> tuple[list, list[str]]:
    """The shapes (None where a pressure cannot be evaluated) and captions of the movie's frames."""
    shapes, captions = [], []
    for Pbar in frame_pressures(design.Pbar, frames):
        P, f = design.P_kPa(Pbar), Pbar / design.Pbar
        try:
            shapes.append(state_at(design, tables, float(Pbar)).shape)
            captions.append(f"{design.name}: P = {P:.2f} kPa ({100 * f:.0f} %)" if Pbar > 0
                            else f"{design.name}: deflated, the cut sheet rolled")
        except InflationError as e:
            log.warning("movie frame at %.4g kPa: %s", P, e)
            shapes.append(None)
            captions.append(f"{design.name}: P = {P:.2f} kPa: no converged table data")
    return shapes, captions


def write_movie(images: list[np.ndarray], path, fps: float) -> None:
    """The frames as a looping GIF (imageio, Pillow's writer), atomically."""
    with atomic_path(path) as tmp:
        iio.imwrite(tmp, np.stack(images), extension=".gif", duration=1000.0 / float(fps), loop=0)


def inflation_movie(smk) -> None:
    """Rule ``inflation_movie``: ``<name>_inflation.gif`` from the deflated cylinder to the design pressure."""
    cfg = smk.params.cfg
    design = read_design(cfg, smk.wildcards.name, smk.input.design)
    tables = read_tables(cfg, smk.input.cell_path, smk.input.ring_path)
    section = cfg["inflation"]
    t0 = time.perf_counter()
    shapes, captions = movie_states(design, tables, section["frames"])
    t1 = time.perf_counter()
    images = fig_inflation.movie_frames(shapes, captions, design.R, read_cut_file(smk.input.pattern), design.L,
                                        tuple(section["movie_size"]))
    t2 = time.perf_counter()
    write_movie(images, smk.output.gif, section["fps"])
    log.info("inflation movie %s: %d frames, shapes %.2f s, render %.2f s, GIF %.2f s", design.name, len(images),
             t1 - t0, t2 - t1, time.perf_counter() - t2)
