"""Bad configurations are refused before any compute, with the field named."""

import copy
import subprocess
import sys

import pytest
import yaml

from kirigami.config import ConfigError, validate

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
    (("plastic", "nu"), 0.5, "plastic.nu"),
    (("plastic", "E_MPa"), -1.0, "plastic.E_MPa"),
    (("elastomer", "model"), "foam", "elastomer.model"),
    (("elastomer", "Jm"), 0, "elastomer.Jm"),
    (("elastomer", "thickness_mm"), 0.05, "elastomer.thickness_mm"),
    (("interface", "law"), "glue", "interface.law"),
    (("interface", "k_factor"), "big", "interface.k_factor"),
    (("load", "Pbar_N_per_mm"), 0.0, "load.Pbar_N_per_mm"),
    (("mesh", "order"), 3, "mesh.order"),
    (("solver", "newton_max_iter"), 1.5, "solver.newton_max_iter"),
    (("cell_grid", "H_over_L"), [0.5, 2.5], "cell_grid.H_over_L.1"),
    (("cell_grid", "delta1_over_L"), [], "cell_grid.delta1_over_L"),
    (("cell_grid", "fields_for"), [[0.6, 0.02]], "cell_grid.fields_for[0]"),
    (("geometry", "slit_width_mm"), 3.5, "cell_grid"),  # every grid cell's slits become impossible
    (("ring", "field_for"), 0.05, "ring.field_for"),
    (("calibration", "k_factor_bounds"), [10.0, 1.0], "calibration.k_factor_bounds"),
    (("geometry", "colour"), "red", "geometry"),  # unknown key
    (("solver",), KeyError, "solver"),  # missing section
]


@pytest.mark.parametrize("path, value, field", BAD, ids=[b[2] for b in BAD])
def test_bad_config_is_refused_naming_the_field(cfg, path, value, field):
    with pytest.raises(ConfigError) as err:
        validate(mutate(cfg, path, value))
    assert field in str(err.value)


def test_default_and_smoke_configs_are_valid(cfg):
    validate(cfg)
    smoke = yaml.safe_load(open(ROOT / "tests" / "smoke.yaml"))
    merged = copy.deepcopy(cfg)
    for k, v in smoke.items():
        merged[k] = {**merged[k], **v} if isinstance(v, dict) else v
    validate(merged)


def test_snakemake_dry_run_refuses_a_bad_config(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("plastic:\n  nu: 0.7\n")
    out = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--configfile", str(bad)], cwd=ROOT,
                         capture_output=True, text=True)
    assert out.returncode != 0
    assert "nu" in out.stdout + out.stderr
