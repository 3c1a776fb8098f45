"""Designs along their inflation (kirigami.design.inflation, plots.inflation, pipeline.inflation).

On load-path tables made from the analytic fixture tables of ``design_tables`` (not FE results): every strain
of the one-pressure table times ``f^0.8`` at the fraction ``f`` of ``Pbar``, so the last recorded pressure
is the one-pressure table itself and every strain grows with the pressure.
"""

import json
from pathlib import Path
from types import SimpleNamespace

import imageio.v3 as iio
import numpy as np
import pandas as pd
import pytest

from design_tables import D_GRID, H_GRID, fixture_cell_strains, fixture_ring
from kirigami.design import inflation as inf
from kirigami.design.balloons import BalloonSettings, build_balloon
from kirigami.design.designs import Design
from kirigami.design.optimisers import Run
from kirigami.design.problems import AxisymmetricProblem, PathProblem
from kirigami.design.shapes import axisymmetric_shape
from kirigami.design.strip_rows import StripAxisymmetricProblem, bulb_frame
from kirigami.models.strip_removal import strip_hoop
from kirigami.inputs.tables import load_cell_table, load_ring_table
from kirigami.inputs.targets import Target
from kirigami.pipeline import inflation as stage
from kirigami.pipeline import inflation_figures
from kirigami.pipeline import plan
from kirigami.pipeline.design import design_shape, save_polydata
from kirigami.plots import inflation as fig

FRACTIONS = (0.125, 0.25, 0.5, 0.75, 1.0)
PBAR = 0.3056


def _path_table(fractions, keys, strains, **cols) -> pd.DataFrame:
    lines = [pd.DataFrame({**keys, **{k: v * f**0.8 for k, v in strains.items()}, **cols, "converged": True,
                           "Pbar_N_per_mm": f * PBAR, "load_fraction": f}) for f in fractions]
    return pd.concat(lines, ignore_index=True)


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """One-pressure and load-path tables of the fixture, ``(cell, ring, cell_path, ring_path)``."""
    d = tmp_path_factory.mktemp("inflation")
    H, D = (a.ravel() for a in np.meshgrid(H_GRID, D_GRID, indexing="ij"))
    ez, ep = fixture_cell_strains(H, D)
    rz, th = fixture_ring(D_GRID)
    cell = _path_table(FRACTIONS, {"H_over_L": H, "delta1_over_L": D}, {"eps_z": ez, "eps_phi": ep})
    ring = _path_table(FRACTIONS, {"delta1_over_L": D_GRID}, {"eps_z": rz, "dtheta_rad": th})
    paths = [d / n for n in ("cell_strains.csv", "ring.csv", "cell_strains_path.csv", "ring_path.csv")]
    cell[cell["load_fraction"] == 1.0].to_csv(paths[0], index=False)
    ring[ring["load_fraction"] == 1.0].to_csv(paths[1], index=False)
    cell.to_csv(paths[2], index=False)
    ring.to_csv(paths[3], index=False)
    return paths


@pytest.fixture(scope="module")
def tables(files):
    return inf.PathTables.read(files[2], files[3])


def _design(problem, u) -> Design:
    return Design("d", problem, {"x": Run("x", np.asarray(u, float), 0.0, 0, 0, 0.0)})


def _profile_target() -> Target:
    return Target("axisymmetric", np.array([[50.0, 0.0], [58.0, 40.0], [52.0, 80.0]]), "t")


def test_design_pressure_reproduces_the_design_code(cfg, files, tables):
    """At the design pressure the rows of design.csv rebuild the shape the design code made from the
    one-pressure tables: the jar's (Eq. 1) and the hook's (Eq. 4, ring and uniform rows)."""
    cells, ring = load_cell_table(files[0]), load_ring_table(files[1], 0.5, 0.18)
    jar = _design(AxisymmetricProblem(_profile_target(), cells, 6, 25, 12.0), np.linspace(0.1, 0.9, 12))
    line = Target("path", np.array([[0.0, 0.0], [0.0, 40.0], [30.0, 90.0]]), "p")
    hook = _design(PathProblem(line, ring, 8, 8, 12.0, cells), [0.5, 0.6, 0.8, 0.95, 0.1, 0.3, 0.7, 0.99])
    for design, kind in ((jar, "axisymmetric"), (hook, "path")):
        d = inf.InflationDesign(kind, kind, design.rows(), design.problem.n_phi, PBAR, cfg)
        state = inf.state_at(d, tables, PBAR)
        assert state.fraction == 1.0
        assert inf.shape_distance(state.shape, design_shape(design)) < 1e-9
    assert set(hook.rows()["row"]) == {"ring", "uniform"} and (hook.rows()["beta_rad"] < 0).any()


def test_strip_rows_follow_eq8_at_each_pressure(cfg, tables):
    """A calabash-like design: Eq. 8 at the pressure, the same as the strip problem on the table there."""
    strips = np.array([False, True, True, False])
    for f in (0.25, 1.0):
        cells = tables.cells_at(f * PBAR)
        hoop = strip_hoop({"elastomer": cfg["elastomer"], "load": {"Pbar_N_per_mm": f * PBAR}}, 16 * 12 / (2 * np.pi))
        prob = StripAxisymmetricProblem(_profile_target(), cells, 4, 16, 12.0, strips, hoop, 0.3)
        p = prob.predict(np.linspace(0.2, 0.7, 8))
        d = inf.InflationDesign("c", "strips", bulb_frame(p, "body", n_phi=16), 16, PBAR, cfg)
        state = inf.state_at(d, tables, f * PBAR)
        assert inf.shape_distance(state.shape, axisymmetric_shape(p["r_mm"], p["z_mm"], float(p["z_top_mm"]))) < 1e-9


def test_balloon_and_deflated_cylinder(cfg, files, tables):
    """A Fig. 1g balloon at the design pressure is build_balloon's; at 0 every balloon is the straight
    cylinder of radius R and height sum H."""
    settings = BalloonSettings.from_config(cfg)
    case = cfg["balloons"]["cases"]["fig1g"]
    ref = build_balloon("fig1g", case, settings, load_cell_table(files[0]), load_ring_table(files[1], 0.5, 0.18))
    d = inf.InflationDesign("fig1g", "balloon", ref.rows(), 8, PBAR, cfg)
    assert inf.shape_distance(inf.state_at(d, tables, PBAR).shape, ref.shape()) < 1e-9
    zero = inf.state_at(d, tables, 0.0)
    line = zero.lines["centre_line"]
    assert np.allclose(line[:, :2], 0.0) and np.isclose(line[-1, 2], ref.H * ref.n_rows)
    assert np.allclose(zero.shape.point_data["radius"], d.R)


def test_shapes_grow_along_the_path(cfg, tables):
    """With strains growing with the pressure the jar grows taller and wider and a bending row's tip turns more."""
    rows = pd.DataFrame({"H_over_L": [0.5, 1.0, 1.5], "delta1_over_L": [0.04, 0.1, 0.16]})
    jar = inf.InflationDesign("jar", "axisymmetric", rows, 25, PBAR, cfg)
    path_rows = pd.DataFrame({"H_over_L": 0.5, "delta1_over_L": [0.06, 0.04, 0.1], "row": ["uniform", "ring", "ring"],
                              "phi_rad": [np.nan, 0.0, 0.0]})
    hook = inf.InflationDesign("hook", "path", path_rows, 8, PBAR, cfg)
    P = [0.0, 0.02, 0.125 * PBAR, 0.6 * PBAR, PBAR]
    m = [inf.measures(inf.state_at(jar, tables, p)) for p in P]
    tip = [inf.measures(inf.state_at(hook, tables, p))["tip_angle_deg"] for p in P]
    assert np.all(np.diff([x["height_mm"] for x in m]) > 0) and np.all(np.diff([x["r_max_mm"] for x in m]) > 0)
    assert tip[0] == 0.0 and np.all(np.diff(tip) > 0)


def test_refusals(cfg, tables, tmp_path):
    """Beyond the recorded path, a row on a failed point, a strip model without load path: each refused, named."""
    rows = pd.DataFrame({"H_over_L": [0.5], "delta1_over_L": [0.05]})
    jar = inf.InflationDesign("jar", "axisymmetric", rows, 25, PBAR, cfg)
    with pytest.raises(inf.InflationError, match="outside the recorded load path"):
        inf.state_at(jar, tables, 1.01 * PBAR)
    df = tables.cell_frame.copy()
    hit = np.isclose(df["H_over_L"], 0.5) & np.isclose(df["delta1_over_L"], 0.04) & np.isclose(df["Pbar_N_per_mm"], 0.5 * PBAR)
    df.loc[hit, "converged"] = False
    df.loc[hit, ["eps_z", "eps_phi"]] = np.nan
    df.to_csv(tmp_path / "cell_path.csv", index=False)
    failed = inf.PathTables.read(tmp_path / "cell_path.csv")
    inf.state_at(jar, failed, PBAR)  # the failed point is at half the pressure only
    with pytest.raises(inf.InflationError, match=r"row\(s\) \[0\] fall where the tables have no converged data"):
        inf.state_at(jar, failed, 0.6 * PBAR)
    eq8 = {**cfg, "removal": {**cfg["removal"], "strip_model": "supercell"}}
    strip_rows = rows.assign(strip_removed=True, w_e_mm=2.0)
    with pytest.raises(inf.InflationError, match="strip table has no load path"):
        inf.InflationDesign("c", "strips", strip_rows, 16, PBAR, eq8)
    with pytest.raises(plan.InflationConfigError, match="inflation.figure_fractions"):
        plan.check_settings({**cfg, "inflation": {**cfg["inflation"], "figure_fractions": [0.3]}})


def test_shape_files_are_named_by_their_pressure(cfg):
    files = plan.shape_files(cfg, "jar")
    assert files[-1] == "shape_P6.40.vtp" and len(files) == len(plan.recorded_fractions(cfg))
    assert plan.shape_files(cfg, "hook")[0] == "shape_P2.50.vtp"
    assert {plan.inflation_designs(cfg)[n]["kind"] for n in ("squash", "calabash", "fig1e")} == {"squash", "strips",
                                                                                                  "balloon"}


def test_movie_has_the_frames_asked_for_and_they_differ(cfg, tables, tmp_path):
    """The rule's movie: ``frames`` frames, each different from the one before (the balloon inflates)."""
    rows = pd.DataFrame({"H_over_L": [0.5, 1.0, 1.5, 1.0], "delta1_over_L": [0.04, 0.1, 0.16, 0.02]})
    d = inf.InflationDesign("jar", "axisymmetric", rows, 25, PBAR, cfg)
    shapes, captions = inflation_figures.movie_states(d, tables, 5)
    images = fig.movie_frames(shapes, captions, d.R, None, d.L, (160, 120))
    inflation_figures.write_movie(images, tmp_path / "m.gif", 8)
    back = iio.imread(tmp_path / "m.gif", index=None)
    assert back.shape[:3] == (5, 120, 160)
    for a, b in zip(back[:-1], back[1:]):
        assert np.abs(a.astype(int) - b.astype(int)).max() > 0


def test_rule_writes_shapes_record_and_figure(cfg, files, tables, tmp_path):
    """Rule ``inflation`` for one design and its figure: a shape per recorded pressure, the check at the
    design pressure, the lines the figure draws."""
    cells = load_cell_table(files[0])
    jar = _design(AxisymmetricProblem(_profile_target(), cells, 5, 25, 12.0), np.linspace(0.2, 0.8, 10))
    jar.rows().to_csv(tmp_path / "design.csv", index=False)
    save_polydata(design_shape(jar), tmp_path / "shape.vtp")
    cfg = {**cfg, "load": {"Pbar_N_per_mm": PBAR, "path_fractions": list(FRACTIONS)}}
    out = {"shapes": [tmp_path / f for f in plan.shape_files(cfg, "jar")], "rows": tmp_path / "rows.csv",
           "lines": tmp_path / "lines.csv", "record": tmp_path / "inflation.json"}
    stage.design_inflation(cfg, "jar", stage.read_tables(cfg, files[2], files[3]),
                           {"design": tmp_path / "design.csv", "shape": tmp_path / "shape.vtp"}, out)
    rec = json.loads(out["record"].read_text())
    assert [p["evaluated"] for p in rec["pressures"]] == [True] * len(FRACTIONS)
    assert rec["design_pressure_shape_vs_shape_vtp_mm"] < 1e-5 and all(Path(p).stat().st_size > 0 for p in out["shapes"])
    lines = pd.read_csv(out["lines"])
    assert sorted(lines["load_fraction"].unique()) == [0.0, *FRACTIONS]
    smk = SimpleNamespace(input=SimpleNamespace(lines=out["lines"], record=out["record"]),
                          output=SimpleNamespace(png=tmp_path / "f.png", pdf=None), wildcards=SimpleNamespace(name="jar"),
                          params=SimpleNamespace(cfg={"inflation": {"figure_fractions": [0.0, 0.5, 1.0]}}))
    inflation_figures.inflation_figure(smk)
    assert (tmp_path / "f.png").stat().st_size > 10_000
