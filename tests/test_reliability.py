"""Faults: a solve that fails is recorded as failed, shown as failed, and never interpolated across;
every result file is written atomically (issue 8, items 3 and 4): a writer interrupted midway (the
library call made to fail) leaves the old file whole and no temporary behind.

The Newton tests use toy potentials (no FE); one FE test forces a real cell to fail on a tiny
order-1 mesh (well under a second).
"""

from __future__ import annotations

import json
import math
import re
from importlib import metadata
from pathlib import Path

import matplotlib.figure
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest
import scipy.sparse as sp
import yaml
from conftest import ROOT
from design_tables import fast_config, write_cell_table

from kirigami import files as logs
from kirigami.fem.newton import NewtonSettings, solve_path
from kirigami.geometry.mesh import load_mesh, save_mesh
from kirigami.inputs.tables import load_cell_table, load_ring_table
from kirigami.models import cell, sweep_tables
from kirigami.pipeline.cells import write_solved
from kirigami.pipeline.design_figures import run_design
from kirigami.pipeline.figure_files import save_figure
from kirigami.plots.cell import plot_cell_strains
from kirigami.plots.ring import plot_ring

SRC = Path(__file__).resolve().parents[1] / "src" / "kirigami"
TINY_MESH = {"order": 1, "size_slit_mm": 0.3, "size_panel_mm": 4.0, "size_hinge_mm": 0.3}


# --------------------------------------------------------------------------- Newton on toy potentials


class Toy:
    """``Pi(z; load) = sum(z^2)/2 - load F sum(z)``, admissible only for ``|z| < limit`` (``+inf`` beyond).

    The equilibrium ``z = load F`` leaves the admissible set at ``load = limit / F``: past it no step
    can converge, as at a cell whose rubber locks.
    """

    def __init__(self, F=2.0, limit=1.0, n=2, hessian=1.0, nan_after=None):
        self.F, self.limit, self.n, self.h, self.nan_after = F, limit, n, hessian, nan_after
        self.force_scale = F * math.sqrt(n)

    def energy(self, z, load):
        if np.any(np.abs(z) >= self.limit):
            return np.inf
        return 0.5 * float(z @ z) - load * self.F * float(z.sum())

    def assemble(self, z, load):
        Pi = self.energy(z, load)
        r = z - load * self.F
        if self.nan_after is not None and load > self.nan_after:
            r = r * np.nan
        return Pi, r, sp.identity(self.n, format="csr") * self.h


SETTINGS = NewtonSettings(rtol=1e-10, max_iter=8, load_steps=4, min_increment=1e-3, max_cutbacks=30,
                          linear_solver="superlu", path_rtol=1e-10)  # every step as strict as the last


def test_a_reachable_ramp_converges():
    out = solve_path(Toy(F=0.5), np.zeros(2), SETTINGS, describe=lambda z: {"z": float(z[0])})
    assert out.converged and out.load == 1.0 and out.reason == ""
    assert out.steps[-1]["z"] == pytest.approx(0.5)


def test_a_ramp_past_the_admissible_set_fails_with_reason_and_the_last_load():
    out = solve_path(Toy(F=2.0, limit=1.0), np.zeros(2), SETTINGS, describe=lambda z: {"z": float(z[0])})
    assert not out.converged
    assert out.cutbacks >= 1 and "cut-backs" in out.reason
    # the last converged load is just below the limit load 0.5 and its state is the equilibrium there
    assert 0.4 < out.load < 0.5
    assert out.steps and out.steps[-1]["load"] == out.load
    assert out.z[0] == pytest.approx(2.0 * out.load, abs=1e-8)
    # every recorded step is a converged one, in increasing load
    loads = [s["load"] for s in out.steps]
    assert loads == sorted(loads) and loads[-1] < 0.5


def test_a_singular_tangent_is_a_failed_step_not_a_crash():
    out = solve_path(Toy(hessian=0.0), np.zeros(2), SETTINGS)
    assert not out.converged and out.load == 0.0
    assert "linear solve failed" in out.reason


def test_a_non_finite_residual_is_a_failure():
    out = solve_path(Toy(F=0.5, nan_after=0.3), np.zeros(2), SETTINGS)
    assert not out.converged and "non-finite" in out.reason and out.load <= 0.3


def test_a_step_crawling_to_the_edge_of_the_admissible_set_fails_as_stalled():
    # past the limit load the Newton step always leaves the admissible set; each line search halves it
    # until it stays inside, so z creeps towards the edge with ever shorter steps
    from kirigami.fem import linsolve
    from kirigami.fem.newton import newton

    def run(stall_iterations):
        s = NewtonSettings(rtol=1e-10, max_iter=60, linear_solver="superlu", stall_iterations=stall_iterations)
        timing = {"assemble_s": 0.0, "solve_s": 0.0, "line_search_s": 0.0}
        return newton(Toy(F=2.0), np.zeros(2), 1.0, s, timing, linsolve.DirectSolver("superlu"))

    ok, z, its, _, reason = run(3)
    assert not ok and "stalled" in reason and np.all(np.abs(z) < 1.0)
    ok_off, _, its_off, _, reason_off = run(0)
    assert not ok_off and "no admissible descent" in reason_off
    # it gives up three iterations after the steps fall below 1e-3 (9 iterations), not when one would
    # fall below 1e-8 (17)
    assert its <= 10 and its_off >= its + 6


def test_a_cutback_halves_the_increment_tried_and_never_retries_the_same_load(caplog):
    # after an easy step the running increment (1.0) exceeds what is left to the stop 0.6, which lies past
    # the limit load 0.5: halving the running increment would retry 0.6 twice from the same state
    s = NewtonSettings(rtol=1e-10, max_iter=8, load_steps=2, min_increment=1e-3, max_cutbacks=30,
                       linear_solver="superlu", path_rtol=1e-10)
    with caplog.at_level("INFO", logger="kirigami"):
        out = solve_path(Toy(F=2.0), np.zeros(2), s, stops=(0.45, 0.6))
    failed = [float(m) for m in re.findall(r"load (\S+) failed", caplog.text)]
    assert not out.converged and 0.45 <= out.load < 0.5 and failed[0] == pytest.approx(0.6)
    assert all(a != b for a, b in zip(failed, failed[1:]))  # never the same load twice in a row
    # the first cut-back: half of the 0.15 tried from 0.45, so the next try is 0.525
    assert failed[1] == pytest.approx(0.525, abs=1e-4)


def test_the_cutback_budget_ends_the_ramp():
    s = NewtonSettings(rtol=1e-10, max_iter=8, load_steps=4, min_increment=1e-9, max_cutbacks=2,
                       linear_solver="superlu")
    out = solve_path(Toy(F=2.0), np.zeros(2), s)
    assert not out.converged and out.cutbacks == 3 and "after 3 cut-backs" in out.reason


# --------------------------------------------------------------------------- a real cell that fails


@pytest.fixture(scope="module")
def failed_record(tmp_path_factory):
    """A real FE cell forced to fail (two Newton iterations a step, one cut-back), as the cell_point rule
    solves and writes it (mesh file, sweep point, JSON record)."""
    cfg = yaml.safe_load(open(ROOT / "config.yaml"))
    cfg["mesh"] = dict(TINY_MESH)
    cfg["solver"] = {**cfg["solver"], "newton_max_iter": 2, "max_cutbacks": 1, "load_steps": 1,
                     "path_rtol": cfg["solver"]["newton_rtol"]}
    d = tmp_path_factory.mktemp("failed")
    save_mesh(d / "m.npz", cell.build_mesh(cfg, 0.5, 0.18))
    write_solved(cell.point_state(cfg, 0.5, 0.18, load_mesh(d / "m.npz")), d / "cell.json")
    return json.loads((d / "cell.json").read_text())


def test_failed_cell_record_has_flag_reason_and_load_and_no_strain(failed_record):
    r = failed_record
    assert r["converged"] is False
    assert r["reason"] and "cut-backs" in r["reason"]
    assert 0.0 <= r["load_reached"] < 1.0
    assert r["eps_phi"] is None and r["eps_z"] is None and r["gamma"] is None
    # the load path keeps only converged steps, each below the load reached
    assert all(p["Pbar_N_per_mm"] <= r["load_reached"] * 0.3056 + 1e-12 for p in r["path"])


def _cell_records(failed):
    """A 2 x 2 grid: three made-up converged points and the real failed one at (0.5, 0.18)."""
    recs = []
    for H in (0.5, 2.0):
        for d in (0.02, 0.18):
            if (H, d) == (0.5, 0.18):
                recs.append(failed)
            else:
                recs.append({"H_over_L": H, "delta1_over_L": d, "converged": True, "reason": "", "load_reached": 1.0,
                             "eps_z": 0.3 - d, "eps_phi": 0.1 * H, "gamma": 0.0, "newton_iterations": 9})
    return recs


def test_cell_table_keeps_the_failed_point_flagged_with_empty_strains(failed_record, tmp_path):
    frame = sweep_tables.cell_table(_cell_records(failed_record))
    logs.write_csv(tmp_path / "cells.csv", frame)
    t = pd.read_csv(tmp_path / "cells.csv")
    assert len(t) == 4 and len(frame) == 4
    bad = t[(t.H_over_L == 0.5) & (t.delta1_over_L == 0.18)].iloc[0]
    assert not bool(bad.converged) and np.isnan(bad.eps_z) and np.isnan(bad.eps_phi)
    assert "cut-backs" in bad.reason and bad.load_reached < 1.0
    assert t.converged.sum() == 3


def test_interpolation_next_to_a_failed_point_is_refused(failed_record, tmp_path, caplog):
    logs.write_csv(tmp_path / "cells.csv", sweep_tables.cell_table(_cell_records(failed_record)))
    with caplog.at_level("WARNING", logger="kirigami"):
        table = load_cell_table(tmp_path / "cells.csv")
    assert "did not converge and are excluded" in caplog.text and "(H/L 0.5, delta1/L 0.18)" in caplog.text
    assert table.failed_points == [(0.5, 0.18)]
    ez, ep = table.strains([0.5, 2.0, 1.0, 0.5, 2.0], [0.02, 0.02, 0.1, 0.18, 0.18])
    # the grid points that converged are returned, anything weighted by the failed corner is NaN
    assert ez[0] == pytest.approx(0.28) and ez[1] == pytest.approx(0.28)
    assert np.isnan(ez[2]) and np.isnan(ez[3]) and np.isnan(ep[2])
    assert ez[4] == pytest.approx(0.12)


def test_the_cell_figure_crosses_out_the_failed_point(failed_record, tmp_path):
    logs.write_csv(tmp_path / "cells.csv", sweep_tables.cell_table(_cell_records(failed_record)))
    figure = plot_cell_strains(pd.read_csv(tmp_path / "cells.csv"))
    for ax in figure.axes[:2]:
        crosses = [ln for ln in ax.get_lines() if ln.get_label() == "not converged"]
        assert len(crosses) == 1 and crosses[0].get_marker() == "x"
        assert list(crosses[0].get_xdata()) == [0.18] and list(crosses[0].get_ydata()) == [0.5]
    save_figure(figure, tmp_path / "f.png")  # and it saves
    assert (tmp_path / "f.png").stat().st_size > 0


def _ring_records():
    recs = []
    for d, th in [(0.02, 0.15), (0.06, 0.08), (0.10, None), (0.14, 0.01), (0.18, 0.0)]:
        ok = th is not None
        recs.append({"delta1_over_L": d, "converged": ok, "reason": "" if ok else "no convergence at load 0.8",
                     "eps_z": 0.3 - d if ok else None, "eps_phi": 0.02 if ok else None, "dtheta_rad": th,
                     "gamma": 0.0 if ok else None, "newton_iterations": 10, "unknowns": 100})
    return recs


def test_ring_table_figure_and_inversion_exclude_a_failed_ring(tmp_path):
    cells = tmp_path / "cells.csv"
    pd.DataFrame({"H_over_L": [0.5] * 3, "delta1_over_L": [0.02, 0.10, 0.18], "eps_z": [0.3, np.nan, 0.1],
                  "eps_phi": [0.05, np.nan, 0.01], "converged": [True, False, True]}).to_csv(cells, index=False)
    frame = sweep_tables.ring_table(_ring_records(), pd.read_csv(cells), 0.5)
    logs.write_csv(tmp_path / "ring.csv", frame)
    t = pd.read_csv(tmp_path / "ring.csv")
    bad = t[t.delta1_over_L == 0.10].iloc[0]
    assert not bool(bad.converged) and np.isnan(bad.eps_z) and np.isnan(bad.dtheta_rad) and bad.reason
    # the cell's eps_z beside the ring's is interpolated over converged cells only (0.02 .. 0.18)
    assert frame.loc[frame.delta1_over_L == 0.06, "eps_z_cell"].iloc[0] == pytest.approx(0.3 - 0.04 / 0.16 * 0.2)
    # the ring figure crosses it out
    figure = plot_ring(pd.read_csv(tmp_path / "ring.csv"))
    crosses = [ln for ln in figure.axes[0].get_lines() if ln.get_label() == "not converged"]
    assert len(crosses) == 1 and list(crosses[0].get_xdata()) == [0.10]
    # a bending angle between the neighbours of the failed ring has no row; outside that gap it has
    table = load_ring_table(tmp_path / "ring.csv", 0.5, 0.18)
    assert table.failed_points == [0.10]
    d, ez = table.row([0.05, 0.03, 0.1, 0.005])
    assert np.isnan(d[0]) and np.isnan(ez[0]) and np.isnan(d[1])
    assert d[2] == pytest.approx(0.02 + 0.04 * 0.05 / 0.07)
    assert d[3] == pytest.approx(0.16)


def test_a_design_never_lands_on_a_failed_point(tmp_path):
    """The design objective charges rows without converged data; the summary lists what was excluded."""
    cfg = fast_config()
    cfg["designs"]["optimisers"].update({"methods": ["lbfgsb-multistart"], "lbfgsb_starts": 1, "lbfgsb_maxiter": 60})
    table = write_cell_table(tmp_path / "c.csv", failed=[(1.0, 0.1)])
    run_design("j", ROOT / "resources/targets/jar.csv", "axisymmetric", 3, 25, cfg, tmp_path / "j",
                      tmp_path / "j" / "fig", cell_table=table)
    s = json.loads((tmp_path / "j" / "summary.json").read_text())
    assert s["tables"]["cell"]["excluded_points"] == [[1.0, 0.1]]
    assert s["objective_terms"]["invalid_rows"] == 0


# --------------------------------------------------------------------------- atomic writes


def test_atomic_path_leaves_the_old_file_when_the_writer_fails(tmp_path):
    target = tmp_path / "a.json"
    logs.write_json(target, {"v": 1})
    for exc in (RuntimeError("disk"), KeyboardInterrupt(), SystemExit(143)):
        with pytest.raises(type(exc)):
            with logs.atomic_path(target) as tmp:
                tmp.write_text('{"v": 2, "half')
                raise exc
        assert json.loads(target.read_text()) == {"v": 1}
        assert sorted(p.name for p in tmp_path.iterdir()) == ["a.json"]  # no hidden temporary left


def test_atomic_path_keeps_the_suffix_and_replaces_whole(tmp_path):
    target = tmp_path / "sub" / "t.csv"
    with logs.atomic_path(target) as tmp:
        assert tmp.parent == target.parent and tmp.suffix == ".csv" and tmp.name.startswith(".t.csv.")
        assert not target.exists()
        tmp.write_text("a\n1\n")
    assert target.read_text() == "a\n1\n" and oct(target.stat().st_mode & 0o777) == "0o644"
    logs.write_csv(target, pd.DataFrame({"a": [2.0]}))
    assert target.read_text() == "a\n2\n" and len(list(target.parent.iterdir())) == 1


def _half_then_fail(exc):
    """A stand-in for a library writer: writes half a file into the path it was given, then raises ``exc``."""

    def write(*args, **kwargs):
        target = next((a for a in args if isinstance(a, (str, Path))), None) or kwargs.get("fname")
        if target is None:  # json.dump(data, f): the open file is the second argument
            args[1].write('{"half')
        else:
            Path(target).write_text("half,")
        raise exc

    return write


def _unchanged_and_clean(target: Path, before: bytes) -> None:
    assert target.read_bytes() == before, "the old file was overwritten by a failed write"
    assert sorted(p.name for p in target.parent.iterdir()) == [target.name], "a temporary was left behind"


INTERRUPTS = [RuntimeError("disk full"), KeyboardInterrupt(), SystemExit(143)]


@pytest.mark.parametrize("exc", INTERRUPTS, ids=lambda e: type(e).__name__)
def test_an_interrupted_json_write_leaves_the_old_file(tmp_path, monkeypatch, exc):
    target = tmp_path / "r.json"
    logs.write_json(target, {"v": 1})
    before = target.read_bytes()
    monkeypatch.setattr(json, "dump", _half_then_fail(exc))
    with pytest.raises(type(exc)):
        logs.write_json(target, {"v": 2})
    _unchanged_and_clean(target, before)


@pytest.mark.parametrize("exc", INTERRUPTS, ids=lambda e: type(e).__name__)
def test_an_interrupted_csv_write_leaves_the_old_file(tmp_path, monkeypatch, exc):
    target = tmp_path / "t.csv"
    logs.write_csv(target, pd.DataFrame({"a": [1.0]}))
    before = target.read_bytes()
    monkeypatch.setattr(pd.DataFrame, "to_csv", lambda self, path, **kw: _half_then_fail(exc)(path))
    with pytest.raises(type(exc)):
        logs.write_csv(target, pd.DataFrame({"a": [2.0]}))
    _unchanged_and_clean(target, before)


@pytest.mark.parametrize("exc", INTERRUPTS, ids=lambda e: type(e).__name__)
def test_an_interrupted_figure_save_leaves_the_old_figure(tmp_path, monkeypatch, exc):
    """save_figure writes the PNG and the PDF each atomically: a failure in the PDF keeps both old files
    whole (the PNG already replaced is a complete new file), and no temporary is left."""
    png, pdf = tmp_path / "f.png", tmp_path / "f.pdf"
    fig = plt.figure()
    fig.gca().plot([0, 1], [0, 1])
    save_figure(fig, png, pdf)
    old_pdf = pdf.read_bytes()
    assert png.read_bytes().startswith(b"\x89PNG") and old_pdf.startswith(b"%PDF")
    real = matplotlib.figure.Figure.savefig

    def savefig(self, fname, **kw):
        if kw.get("format") == "pdf":
            _half_then_fail(exc)(fname)
        return real(self, fname, **kw)

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", savefig)
    fig = plt.figure()
    with pytest.raises(type(exc)):
        save_figure(fig, png, pdf)
    plt.close(fig)
    assert pdf.read_bytes() == old_pdf and png.read_bytes().startswith(b"\x89PNG")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.pdf", "f.png"], "a temporary was left behind"


def test_a_writer_that_fails_inside_atomic_path_leaves_nothing(tmp_path, monkeypatch):
    """A writer of any library (here numpy's savez) failing inside an atomic_path block: no target, no temporary."""
    target = tmp_path / "sub" / "m.npz"
    monkeypatch.setattr(np, "savez", _half_then_fail(OSError("quota")))
    with pytest.raises(OSError):
        with logs.atomic_path(target) as tmp:
            np.savez(tmp, a=np.zeros(3))
    assert not target.exists() and list(target.parent.iterdir()) == []


# --------------------------------------------------------------------------- dependencies


def _norm(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def test_constraints_pin_the_installed_stack_and_nothing_machine_specific():
    """constraints.txt (what `make setup` installs through) pins exactly what this venv runs: every
    installed distribution at its installed version, never the editable package or a local path."""
    root = SRC.parents[1]
    lines = [ln.split("#", 1)[0].strip() for ln in (root / "constraints.txt").read_text().splitlines()]
    pins = {}
    for ln in filter(None, lines):
        assert not ln.startswith("-e") and "@" not in ln and "/" not in ln, f"not portable: {ln}"
        name, _, version = ln.split(";", 1)[0].partition("==")
        assert version, f"not an exact pin: {ln}"
        pins[_norm(name)] = version.strip()
    assert "kirigami" not in pins
    installed = {_norm(d.metadata["Name"]): d.version for d in metadata.distributions()}
    ignore = {"kirigami", "pip", "setuptools", "wheel"}
    unpinned = sorted(set(installed) - set(pins) - ignore)
    wrong = sorted(f"{n}: pinned {pins[n]}, installed {installed[n]}" for n in pins if n in installed and installed[n] != pins[n])
    missing = sorted(set(pins) - set(installed))
    assert not unpinned, f"installed but not pinned (run `make constraints`): {unpinned}"
    assert not wrong, f"pins differ from the venv: {wrong}"
    assert not missing, f"pinned but not installed: {missing}"
    assert "-c constraints.txt" in (root / "Makefile").read_text()


def test_the_conda_environment_installs_the_project_through_the_constraints():
    """workflow/envs/kirigami.yaml (for --software-deployment-method conda): Python 3.11 and the project
    installed by pip with constraints.txt; its paths name the project both from workflow/envs/ and from
    .snakemake/conda/, where Snakemake copies the file before it creates the environment."""
    root = SRC.parents[1]
    env = yaml.safe_load((root / "workflow" / "envs" / "kirigami.yaml").read_text())
    deps = env["dependencies"]
    assert any(isinstance(d, str) and d.replace(" ", "").startswith("python=3.11") for d in deps), deps
    pip = next(d["pip"] for d in deps if isinstance(d, dict) and "pip" in d)
    flags = dict(line.split(None, 1) for line in pip)
    assert set(flags) == {"-c", "-e"}, pip
    for folder in (root / "workflow" / "envs", root / ".snakemake" / "conda"):
        assert (folder / flags["-c"]).resolve() == root / "constraints.txt"
        assert (folder / flags["-e"]).resolve() == root


class Quartic:
    """``Pi(z; load) = sum(z^4/4 + z^2/2) - load F sum(z)``: Newton converges quadratically, not in one step."""

    def __init__(self, F=3.0, n=3):
        self.F, self.n, self.force_scale = F, n, F * math.sqrt(n)

    def energy(self, z, load):
        return float(np.sum(z**4 / 4 + z**2 / 2)) - load * self.F * float(z.sum())

    def assemble(self, z, load):
        return self.energy(z, load), z**3 + z - load * self.F, sp.diags(3 * z**2 + 1.0, format="csr")


def test_steps_short_of_the_full_load_stop_at_path_rtol_and_the_last_at_rtol():
    """A loose ``path_rtol`` saves Newton iterations on the way and changes nothing at the full load."""
    strict = NewtonSettings(rtol=1e-12, max_iter=30, load_steps=4, linear_solver="superlu", path_rtol=1e-12)
    loose = NewtonSettings(rtol=1e-12, max_iter=30, load_steps=4, linear_solver="superlu", path_rtol=1e-2)
    a, b = (solve_path(Quartic(), np.zeros(3), s) for s in (strict, loose))
    assert a.converged and b.converged
    assert b.iterations < a.iterations
    assert all(s["residual"] <= 1e-2 * Quartic().force_scale for s in b.steps[:-1])
    assert b.steps[-1]["load"] == 1.0 and b.steps[-1]["residual"] <= 1e-12 * Quartic().force_scale
    assert np.allclose(a.z, b.z, rtol=0, atol=1e-12)
