"""The design tool outside the repository (issue 16): a non-editable install, used from a folder of one's own.

The project is built as a wheel from a copy of what the wheel is made of (nothing is written into the
checkout), installed without its dependencies into a fresh virtual environment that borrows the
dependencies of the running one (a ``.pth`` line: the running environment's own editable install of
``kirigami`` is not seen there, so every ``kirigami`` import comes from the wheel), and then:

- the README's "Design your own balloon" commands run, as written, in a temporary folder;
- ``examples/design_a_balloon.py`` runs there too;
- the shipped data (schema, config, tables, targets) are read through ``importlib.resources``.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

from conftest import ROOT

#: what the wheel is built from (src/kirigami/data links into results/tables, resources/targets, config.yaml)
BUILD_FILES = ("pyproject.toml", "README.md", "LICENSE", "config.yaml")
BUILD_DIRS = ("src", "resources/targets", "results/tables")


def readme_block() -> str:
    """The commands between the README's ``design-your-own`` markers."""
    text = (ROOT / "README.md").read_text()
    m = re.search(r"<!-- design-your-own:start -->\s*```bash\n(.*?)```\s*<!-- design-your-own:end -->", text, re.S)
    assert m, "README.md has no design-your-own block"
    return m.group(1)


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
    """A fresh virtual environment with the project's wheel installed (not editable); its ``bin`` folder."""
    tmp = tmp_path_factory.mktemp("install")
    src = tmp / "project"
    for f in BUILD_FILES:
        (src / f).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / f, src / f)
    for d in BUILD_DIRS:
        shutil.copytree(ROOT / d, src / d, symlinks=True,
                        ignore=shutil.ignore_patterns("__pycache__", "*.egg-info", ".*"))
    wheels = tmp / "wheels"
    build = subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", str(wheels), str(src)],
                           capture_output=True, text=True, timeout=600)
    if build.returncode != 0 and "No matching distribution" in build.stderr:
        pytest.skip("the build backend (setuptools) cannot be fetched: no package index")
    assert build.returncode == 0, build.stderr[-3000:]
    wheel = next(wheels.glob("kirigami-*.whl"))
    venv = tmp / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True, timeout=120)
    vpy = venv / "bin" / "python"
    out = subprocess.run([sys.executable, "-m", "pip", "--python", str(vpy), "install", "-q", "--no-deps", "--no-index",
                          str(wheel)], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    site = subprocess.run([str(vpy), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                          capture_output=True, text=True, check=True).stdout.strip()
    (Path(site) / "borrowed_dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    return venv / "bin"


def run_in(folder: Path, bin_dir: Path, script: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PATH": f"{bin_dir}{os.pathsep}{os.environ['PATH']}", "MPLBACKEND": "Agg",
           "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
    env.pop("PYTHONPATH", None)
    return subprocess.run(["bash", "-euo", "pipefail", "-c", script], cwd=folder, env=env, capture_output=True,
                          text=True, timeout=900)


def test_the_package_comes_from_the_wheel_with_its_data(installed, tmp_path):
    code = ("import kirigami, kirigami.inputs.packaged as p, kirigami.inputs.schema as s; "
            "print(kirigami.__file__); print(p.packaged_table('cell')); print(p.packaged_table('ring')); "
            "print(p.packaged_target('resources/targets/jar.csv')); print(len(s.load_schema()['properties']))")
    out = subprocess.run([str(installed / "python"), "-c", code], cwd=tmp_path, capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    where, cell, ring, jar, n = out.stdout.split("\n")[:5]
    assert str(ROOT) not in where and "site-packages" in where
    for p in (cell, ring, jar):
        assert Path(p).is_file() and not Path(p).is_symlink() and str(ROOT) not in p
    assert Path(cell).read_bytes() == (ROOT / "results/tables/cell_strains.csv").read_bytes()
    assert int(n) > 10


def test_readme_commands_work_outside_the_repository(installed, tmp_path):
    out = run_in(tmp_path, installed, readme_block())
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-5000:]
    assert re.search(r"kirigami \d+\.\d+", out.stdout)
    for f in ("design.csv", "summary.json", "cut_pattern.svg", "shape.vtp", "bottle.png", "cut_pattern.dxf",
              "cut_pattern.pdf", "render_bottle.png"):
        assert (tmp_path / "bottle" / f).is_file(), f
    assert "using --rows" in out.stderr             # the sizes chosen for the user are said
    assert (tmp_path / "bottle_strips" / "design_first.csv").is_file()


def test_example_script_runs_outside_the_repository(installed, tmp_path):
    out = run_in(tmp_path, installed, f"python {ROOT / 'examples' / 'design_a_balloon.py'} ex")
    assert out.returncode == 0, out.stderr[-5000:]
    for f in ("sheet.svg", "bottle.stl", "bottle.png", "bottle/design.csv", "bottle/summary.json"):
        assert (tmp_path / "ex" / f).is_file(), f
    assert "BalloonDesign('bottle', axisymmetric" in out.stdout


def test_bad_input_outside_the_repository(installed, tmp_path):
    (tmp_path / "bad.csv").write_text("a,b\n1,2\n")
    out = run_in(tmp_path, installed, "kirigami design --target bad.csv --out x || echo status=$?")
    assert "status=2" in out.stdout
    assert "--kind not given" in out.stderr and out.stderr.count("\n") <= 2
    assert not (tmp_path / "x").exists()
