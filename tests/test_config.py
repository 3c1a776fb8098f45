"""Bad configurations are refused before any compute, with the field named."""

import copy
import subprocess
import sys

import pytest
import yaml

from kirigami.inputs.config import ConfigError, allowed, load, validate
from kirigami.inputs.sections import cell_params_mm
from kirigami.inputs.sections import Geometry, RingSettings

from conftest import ROOT


def mutate(cfg, path, value):
    cfg = copy.deepcopy(cfg)
    node = cfg
    for key in path[:-1]:
        node = node[key]
    if value is KeyError:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return cfg


BAD = [
    # (path, bad value, field named, the allowed range/choices the message must state)
    (("plastic", "nu"), 0.5, "plastic.nu", "[0, 0.5)"),
    (("plastic", "E_MPa"), -1.0, "plastic.E_MPa", "(0, 1000000]"),
    (("elastomer", "model"), "foam", "elastomer.model", "one of two_field, smeared"),
    (("elastomer", "Jm"), 0, "elastomer.Jm", "(0, 1000]"),
    (("elastomer", "thickness_mm"), 0.05, "elastomer.thickness_mm", "(0.0762, 100]"),
    (("interface", "law"), "glue", "interface.law", "one of linear, gent"),
    (("interface", "k_factor"), "big", "interface.k_factor", "a number in (0, 1000000]"),
    (("load", "Pbar_N_per_mm"), 0.0, "load.Pbar_N_per_mm", "(0, 10]"),
    (("mesh", "order"), 3, "mesh.order", "one of 1, 2"),
    (("mesh", "size_hinge_mm"), 0.0, "mesh.size_hinge_mm", "[0.005, 5]"),
    (("solver", "newton_max_iter"), 1.5, "solver.newton_max_iter", "an integer in [2, 500]"),
    (("solver", "linear_solver"), "umfpack", "solver.linear_solver", "one of auto, pardiso, superlu"),
    (("geometry", "L_mm"), True, "geometry.L_mm", "a number in (0, 1000]"),
    (("cell_grid", "H_over_L"), [0.5, 2.5], "cell_grid.H_over_L[1]", "[0.5, 2]"),
    (("cell_grid", "H_over_L"), [0.5, 0.5], "cell_grid.H_over_L", "no repeats"),
    (("cell_grid", "H_over_L"), [0.5, 0.5004], "cell_grid.H_over_L[1]", "at most 3 decimals"),
    (("cell_grid", "delta1_over_L"), [], "cell_grid.delta1_over_L", "at least 1 item"),
    (("cell_grid", "fields_for"), [[0.6, 0.02]], "cell_grid.fields_for[0]", "H/L in cell_grid.H_over_L"),
    (("geometry", "slit_width_mm"), 3.5, "geometry.slit_width_mm", "geometry.slit_width_mm < 2.64 mm"),  # slits impossible
    (("ring", "field_for"), 0.05, "ring.field_for", "one of 0.02, 0.04"),
    (("ring", "n_cells"), 1, "ring.n_cells", "an integer in [2, 64]"),
    (("ring", "delta1_over_L"), [0.04, 0.0401], "ring.delta1_over_L[1]", "at most 3 decimals"),
    (("calibration", "k_factor_bounds"), [10.0, 1.0], "calibration.k_factor_bounds", "0 < low < high"),
    (("geometry", "colour"), "red", "geometry", "L_mm, delta2_over_L, slit_width_mm only"),  # unknown key
    (("solver",), KeyError, "(top level)", "required keys"),  # missing section
    (("out_dir",), "", "out_dir", "a non-empty string"),
    # the sections without a test before (issue 8)
    (("designs", "jar", "kind"), "spiral", "designs.jar.kind", "one of axisymmetric, path"),
    (("designs", "jar", "rows"), 0, "designs.jar.rows", "an integer in [1, 500]"),
    (("designs", "jar", "n_phi"), 2, "designs.jar.n_phi", "an integer in [3, 500]"),
    (("designs", "jar", "target"), "resources/targets/none.csv", "designs.jar.target", "an existing CSV"),
    (("designs", "jar", "target"), "resources/targets/hook.csv", "designs.jar.target", "columns r, z of an axisymmetric"),
    (("designs", "hook", "n_phi"), 16, "designs.hook.n_phi", "allowed: 8"),
    (("designs", "hook", "shape"), "s", "designs.hook", "target, kind, rows, n_phi only"),
    (("designs", "resolution", "design"), "hook", "designs.resolution.design", "one of jar"),
    (("designs", "resolution", "n_z"), [0, 4], "designs.resolution.n_z[0]", "[1, 500]"),
    (("designs", "optimisers", "methods"), ["simplex"], "designs.optimisers.methods[0]", "one of nelder-mead"),
    (("designs", "optimisers", "seed"), -1, "designs.optimisers.seed", "[0, inf)"),
    (("designs", "optimisers", "de_popsize"), 1, "designs.optimisers.de_popsize", "[2, 1000]"),
    (("strip", "worked_example", "eps_z"), -0.9, "strip.worked_example.eps_z", "[-0.5, 5]"),
    (("strip", "worked_example", "eps_tot"), 5.0, "strip.worked_example.eps_tot", "(0.428, 3.59]"),
    (("strip", "worked_example", "eps_tot"), 5.0, "strip.worked_example.eps_tot", "strip.worked_example.eps_phi_e"),
    (("strip", "Jm_sensitivity"), [0], "strip.Jm_sensitivity[0]", "(0, 1000]"),
    (("strip", "worked_example"), KeyError, "strip", "required keys worked_example, Jm_sensitivity"),
    (("k_sensitivity", "factors"), [1.0], "k_sensitivity.factors", "at least 2 items"),
    (("k_sensitivity", "factors"), [0.0, 1.0], "k_sensitivity.factors[0]", "(0, 1000000]"),
    (("k_sensitivity", "factors"), [0.1, 0.1234567], "k_sensitivity.factors[1]", "6 significant digits"),
    (("k_sensitivity", "laws"), ["glue"], "k_sensitivity.laws[0]", "one of linear, gent"),
    (("k_sensitivity", "cells"), [[0.5]], "k_sensitivity.cells[0]", "exactly 2 items"),
    (("k_sensitivity", "cells"), [[0.5, 0.3]], "k_sensitivity.cells[0][1]", "[0.02, 0.18]"),
    (("k_sensitivity", "cells"), [[0.5, 0.0205]], "k_sensitivity.cells[0][1]", "at most 3 decimals"),
    (("calibration", "H_over_L"), 1.0005, "calibration.H_over_L'", "at most 3 decimals"),
    (("mesh_convergence", "factors"), [1.0], "mesh_convergence.factors", "at least 2 items"),
    (("mesh_convergence", "factors"), [0.01, 1.0], "mesh_convergence.factors[0]", "[0.1, 10]"),
    (("mesh_convergence", "cells"), [], "mesh_convergence.cells", "at least 1 item"),
    (("mesh_convergence", "cells"), [[2.5, 0.02]], "mesh_convergence.cells[0][0]", "[0.5, 2]"),
    (("balloons", "rows"), 0, "balloons.rows", "an integer in [1, 500]"),
    (("balloons", "cases", "fig1e", "stiff"), "yes", "balloons.cases.fig1e.stiff", "true or false"),
    (("render", "extra_designs"), [""], "render.extra_designs[0]", "a non-empty string"),
    (("removal", "strip_rule"), "wide", "removal.strip_rule", "one of paper, tip_to_tip"),
    (("removal", "squash", "n_phi"), 18, "removal.squash.n_phi", "a multiple of 4"),
    (("removal", "calabash", "target"), "none.csv", "removal.calabash.target", "an existing CSV"),
]


@pytest.mark.parametrize("path, value, field, rule", BAD, ids=[f"{b[2]}={b[1]!r}"[:60] for b in BAD])
def test_bad_config_is_refused_naming_the_field_and_the_allowed_range(cfg, path, value, field, rule):
    with pytest.raises(ConfigError) as err:
        validate(mutate(cfg, path, value))
    msg = str(err.value)
    assert f"config field '{field}" in msg, msg
    assert "allowed" in msg or "needs" in msg, msg
    assert rule in msg, msg


def test_a_wide_slit_is_refused_as_the_key_the_user_wrote(cfg):
    """Issue 13: a 5 mm slit width is named as geometry.slit_width_mm (not as the cell's ``b`` or ``delta2``),
    with the value, every key the condition involves and the bound on each that would make the cells feasible."""
    with pytest.raises(ConfigError) as err:
        validate(mutate(cfg, ("geometry", "slit_width_mm"), 5.0))
    msg = str(err.value)
    assert msg.startswith("config field 'geometry.slit_width_mm' = 5 mm"), msg
    for key in ("geometry.delta2_over_L = 0.03", "cell_grid.H_over_L[0] = 0.5", "geometry.L_mm = 12 mm"):
        assert key in msg, msg
    assert "allowed" in msg and "geometry.slit_width_mm < 2.64 mm" in msg and "cell_grid.H_over_L[0] > 0.8933" in msg
    assert "delta2 (" not in msg and "b (" not in msg, msg  # not the geometry layer's own parameter names


def test_an_impossible_cell_names_its_own_keys(cfg):
    """The horizontal slit of a grid column, and a reference cell outside the grid, each by their key."""
    wide = mutate(mutate(cfg, ("geometry", "slit_width_mm"), 4.0), ("cell_grid", "H_over_L"), [2.0])
    wide["cell_grid"]["fields_for"] = []
    with pytest.raises(ConfigError) as err:
        validate(wide)
    msg = str(err.value)
    assert "cell_grid.delta1_over_L[8] = 0.18" in msg and "horizontal slit" in msg, msg
    assert "cell_grid.delta1_over_L[8] < 0.1667" in msg and "geometry.slit_width_mm < 2.64 mm" in msg, msg  # every cell: the rings of H/L 0.5
    ref = mutate(mutate(cfg, ("geometry", "slit_width_mm"), 3.5), ("cell_grid", "H_over_L"), [1.0, 2.0])
    ref["cell_grid"]["fields_for"] = [[2.0, 0.02]]
    with pytest.raises(ConfigError) as err:
        validate(ref)
    msg = str(err.value)
    assert "the k_sensitivity cell (H/L = 0.5, delta1/L = 0.02)" in msg and "k_sensitivity.cells[1][0] > 0.6433" in msg, msg


def test_config_sections_as_typed_objects(cfg):
    g = Geometry.from_config(cfg["geometry"])
    assert g.cell_mm(0.5, 0.02) == cell_params_mm(cfg, 0.5, 0.02) == {
        "L": 12.0, "H": 6.0, "delta1": 0.24, "delta2": 0.03 * 12.0, "b": 0.3}
    assert RingSettings.from_config(cfg["ring"]).n_cells == cfg["ring"]["n_cells"]


ISSUE_8_SECTIONS = {"out_dir", "geometry", "plastic", "elastomer", "interface", "load", "mesh", "mesh_convergence",
                    "solver", "cell_grid", "k_sensitivity", "calibration", "ring", "strip", "designs"}
SCHEMA = yaml.safe_load(open(ROOT / "workflow" / "schemas" / "config.schema.yaml"))


def test_every_section_of_issue_8_has_a_bad_config_test():
    assert ISSUE_8_SECTIONS <= {b[0][0] for b in BAD}


@pytest.mark.parametrize("section", [k for k, v in SCHEMA["properties"].items() if v.get("type") == "object"])
def test_every_section_refuses_an_unknown_key(cfg, section):
    """Also the sections added after issue 8: a misspelt key is refused, with the keys allowed."""
    if section not in cfg:
        pytest.skip(f"{section} is not in config.yaml")
    with pytest.raises(ConfigError) as err:
        validate(mutate(cfg, (section, "no_such_key"), 1))
    msg = str(err.value)
    assert f"config field '{section}'" in msg and "'no_such_key' was unexpected" in msg and "allowed: the keys" in msg


def test_allowed_text_of_schema_fragments():
    assert allowed({"type": "number", "exclusiveMinimum": 0, "maximum": 1}) == "a number in (0, 1]"
    assert allowed({"type": "integer", "minimum": 2}) == "an integer in [2, inf)"
    assert allowed({"enum": ["a", "b"]}) == "one of a, b"
    assert allowed({"type": "array", "minItems": 2, "items": {"type": "number", "maximum": 3.5}}) == \
        "a list of at least 2 items, each a number in (-inf, 3.5]"


def test_config_file_faults_are_refused(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        load(tmp_path / "none.yaml")
    (tmp_path / "bad.yaml").write_text("plastic: [1, 2\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load(tmp_path / "bad.yaml")
    (tmp_path / "list.yaml").write_text("- 1\n- 2\n")
    with pytest.raises(ConfigError, match="mapping"):
        load(tmp_path / "list.yaml")


def test_default_and_smoke_configs_are_valid(cfg):
    validate(cfg)
    smoke = yaml.safe_load(open(ROOT / "tests" / "smoke.yaml"))
    merged = copy.deepcopy(cfg)
    for k, v in smoke.items():
        merged[k] = {**merged[k], **v} if isinstance(v, dict) else v
    validate(merged)


@pytest.mark.parametrize("text, words", [
    ("plastic:\n  nu: 0.7\n", ["plastic", "nu", "0.5"]),                      # the schema (Snakemake's validate)
    ("designs:\n  hook:\n    n_phi: 16\n", ["designs.hook.n_phi", "allowed: 8"]),  # a cross-field check
    ("cell_grid:\n  H_over_L: [0.5, 0.5004]\n", ["cell_grid.H_over_L[1]", "3 decimals"]),
    ("products:\n  designs: [jar, vase]\n", ["products.designs", "'vase'", "allowed: all, or names among"]),
])
def test_snakemake_dry_run_refuses_a_bad_config(tmp_path, text, words):
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    out = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--configfile", str(bad)], cwd=ROOT,
                         capture_output=True, text=True)
    assert out.returncode != 0
    for w in words:
        assert w in out.stdout + out.stderr, out.stdout + out.stderr
