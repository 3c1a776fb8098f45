"""Entry points of the Snakemake rules: each turns a rule's files and wildcards into one call.

A rule's ``run:`` is a single line, ``kw.<rule>(input, output, params, wildcards, log)``;
here the wildcards become numbers, the rule's log receives the progress lines,
and the stage function of the package does the work.
"""

from __future__ import annotations

import json

from kirigami.files import log_to


def _records(paths) -> list[dict]:
    """The JSON records of a sweep's points; a corrupted file is named."""
    out = []
    for p in paths:
        try:
            with open(p) as f:
                out.append(json.load(f))
        except json.JSONDecodeError as e:
            raise ValueError(f"{p} is not valid JSON ({e}); delete it and rerun to recompute that point") from None
    return out


def cell_mesh(input, output, params, wildcards, log):
    from kirigami.models import cell
    from kirigami.geometry import mesh

    with log_to(log[0]):
        mesh.save_mesh(output[0], cell.build_mesh(params.cfg, float(wildcards.H), float(wildcards.d)))


def mesh_convergence(input, output, params, wildcards, log):
    from kirigami.models import convergence

    mc = params.cfg["mesh_convergence"]
    with log_to(log[0]):
        convergence.run(params.cfg, mc["cells"], mc["factors"], output.csv)


def cell_point(input, output, params, wildcards, log, vtu=False, k_factor=None):
    from kirigami.models import cell

    with log_to(log[0]):
        out_json = output.json if vtu else output[0]
        cell.run_point(params.cfg, float(wildcards.H), float(wildcards.d), input[0], out_json,
                       vtu_path=output.vtu if vtu else None, k_factor=k_factor)


def cell_field(input, output, params, wildcards, log):
    cell_point(input, output, params, wildcards, log, vtu=True)


def cell_point_fitted(input, output, params, wildcards, log):
    with open(input.fit) as f:
        fit = json.load(f)
    if not fit.get("fitted"):
        raise ValueError(f"{input.fit}: the k calibration did not fit ({fit.get('reason')}); no fitted database")
    k = fit["k_factor"]
    cell_point([input.mesh], output, params, wildcards, log, k_factor=k)


def cell_table(input, output, params, wildcards, log):
    from kirigami.models import cell
    from kirigami.plots import cell as fig

    with log_to(log[0]):
        cell.gather_table(_records(input), output.csv)
        if "png" in output.keys():
            fig.plot_cell_strains(output.csv, output.png, output.pdf, title_suffix=params.get("title_suffix", ""))


def fig2a(input, output, params, wildcards, log):
    from kirigami.plots import cell as fig

    with log_to(log[0]):
        fig.plot_cell_strains(input[0], output.png, output.pdf)


def geometry_figure(input, output, params, wildcards, log):
    from kirigami.plots import geometry as fig

    with log_to(log[0]):
        fig.plot_geometry_from_config(params.cfg, output.png, output.pdf)


def k_sensitivity_point(input, output, params, wildcards, log):
    from kirigami.models import sensitivity as calibration

    with log_to(log[0]):
        calibration.sensitivity_point(params.cfg, float(wildcards.H), float(wildcards.d), wildcards.law,
                                      float(wildcards.k), input[0], output[0])


def k_sensitivity(input, output, params, wildcards, log):
    from kirigami.models import sensitivity as calibration
    from kirigami.plots import sensitivity as fig

    with log_to(log[0]):
        calibration.sensitivity_table(_records(input), output.csv)
        fig.plot_k_sensitivity(output.csv, output.png, output.pdf)


def k_calibration(input, output, params, wildcards, log):
    from kirigami.models import sensitivity as calibration

    with log_to(log[0]):
        calibration.fit_k_factor(params.cfg, input[0], output[0])


def ring_point(input, output, params, wildcards, log, vtu=False):
    from kirigami.models import ring

    with log_to(log[0]):
        ring.run_point(params.cfg, float(wildcards.d), output.json if vtu else output[0], vtu_path=output.vtu if vtu else None)


def ring_field(input, output, params, wildcards, log):
    ring_point(input, output, params, wildcards, log, vtu=True)


def ring_table(input, output, params, wildcards, log):
    from kirigami.models import ring
    from kirigami.plots import ring as fig

    with log_to(log[0]):
        ring.gather_table(_records(input.rings), input.cells, params.H_over_L, output.csv)
        fig.plot_ring(output.csv, output.png, output.pdf)


def design(input, output, params, wildcards, log):
    from pathlib import Path

    from kirigami.design import inverse as kdesign

    spec = params.spec
    with log_to(log[0]):
        kdesign.run_design(wildcards.name, input.target, spec["kind"], spec["rows"], spec["n_phi"], params.cfg,
                           Path(output.design).parent, output.png[: -len(".png")], input.cell_table,
                           input.get("ring_table"), summary_name=Path(output.summary).name)


def design_summary(input, output, params, wildcards, log):
    import json
    from pathlib import Path

    from kirigami.models import column
    from kirigami.files import write_json

    with log_to(log[0]):
        check = json.loads(Path(input.column[0]).read_text()) if input.column else None
        write_json(output[0], column.summary_with_check(json.loads(Path(input.summary).read_text()), check))


def jar_resolution(input, output, params, wildcards, log):
    from kirigami.design import inverse as kdesign

    with log_to(log[0]):
        kdesign.resolution_study(input.target, input.cell_table, params.cfg, output.csv, output.png[: -len(".png")])


def balloon(input, output, params, wildcards, log):
    from pathlib import Path

    from kirigami.design import balloons as kballoon

    with log_to(log[0]):
        kballoon.run_balloon(wildcards.name, params.cfg, input.cell_table, input.ring_table, Path(output.design).parent)


def fig1_balloons(input, output, params, wildcards, log):
    from pathlib import Path

    from kirigami.plots import balloons as fig

    with log_to(log[0]):
        fig.plot_balloons([Path(p).parent for p in input], output.png, output.pdf)


def render(input, output, params, wildcards, log):
    from pathlib import Path

    from kirigami.plots import render as krender

    with log_to(log[0]):
        krender.render_named(wildcards.name, Path(input.shape).parent, output.png, params.L_mm)


def rule_sections(rules, config) -> dict:
    """For provenance.json, per rule (Snakemake's ``workflow.rules``): its output patterns, their regexes and
    the config sections its params hold (``section(...)`` dicts; a change in them reruns the rule)."""
    from snakemake.io import regex_from_filepattern

    out = {}
    for r in rules:
        if r.name in ("all", "provenance"):
            continue
        sections = set()
        for value in r.params:
            if isinstance(value, dict) and value and set(value) <= set(config):
                sections |= set(value)
        out[r.name] = {"outputs": [str(o) for o in r.output],
                       "output_regex": [regex_from_filepattern(str(o)) for o in r.output],
                       "config_sections": sorted(sections)}
    return out


def provenance(input, output, params, wildcards, log):
    """``provenance.json``: every result file under ``out_dir`` with its sha256, the rule that wrote it and
    the config sections that rule reads; the whole config, its sha256, the software and the git commit."""
    import hashlib
    import platform
    from importlib import metadata
    from pathlib import Path

    from kirigami.files import write_json

    out = Path(params.out_dir)
    import re

    rules = {name: {**r, "_re": [re.compile(x) for x in r["output_regex"]]} for name, r in params.rules.items()}
    files = {}
    with log_to(log[0]):
        for f in sorted(out.rglob("*")):
            rel = f.relative_to(out)
            if not f.is_file() or rel.parts[0] in ("logs", "benchmarks") or f.name.startswith(".") \
                    or f == Path(output.json):
                continue
            rule = next((n for n, r in rules.items() if any(rx.match(str(f)) for rx in r["_re"])), None)
            files[str(f)] = {"sha256": hashlib.sha256(f.read_bytes()).hexdigest(), "bytes": f.stat().st_size,
                             "rule": rule, "config_sections": rules[rule]["config_sections"] if rule else None}
        head, commit = Path(".git/HEAD"), None
        if head.is_file():
            ref = head.read_text().strip()
            commit = ref
            if ref.startswith("ref: "):
                loose = Path(".git") / ref[5:]
                packed = Path(".git/packed-refs")
                if loose.is_file():
                    commit = loose.read_text().strip()
                elif packed.is_file():
                    commit = next((ln.split()[0] for ln in packed.read_text().splitlines()
                                   if ln.endswith(" " + ref[5:])), ref)
        versions = {}
        for pkg in ("kirigami", "numpy", "scipy", "scikit-fem", "gmsh", "pandas", "pyvista", "vtk", "shapely",
                    "pypardiso", "snakemake"):
            try:
                versions[pkg] = metadata.version(pkg)
            except metadata.PackageNotFoundError:
                versions[pkg] = None
        cfg_text = json.dumps(params.config, sort_keys=True)
        write_json(output.json, {
            "note": "each file: the rule that wrote it and the config sections that rule reads; their values are "
                    "under 'config' (the whole configuration this run used)",
            "config": params.config, "config_sha256": hashlib.sha256(cfg_text.encode()).hexdigest(),
            "git_commit_at_run": commit, "python": platform.python_version(), "versions": versions,
            "rules": {n: {k: v for k, v in r.items() if k not in ("_re", "output_regex")} for n, r in rules.items()},
            "files": files})


def squash(input, output, params, wildcards, log):
    from pathlib import Path

    from kirigami.design import removal

    with log_to(log[0]):
        removal.run_squash(params.cfg, input.target, input.cell_table, input.ring_table, Path(output.design).parent,
                           output.png[: -len(".png")], summary_name=Path(output.summary).name)


def calabash(input, output, params, wildcards, log):
    from pathlib import Path

    from kirigami.design import removal

    with log_to(log[0]):
        removal.run_calabash(params.cfg, input.target, input.cell_table, Path(output.design).parent,
                             output.png[: -len(".png")], summary_name=Path(output.summary).name)


def supercell_point(input, output, params, wildcards, log):
    from kirigami.models import supercell

    with log_to(log[0]):
        supercell.run_point(params.cfg, float(wildcards.H), float(wildcards.d), wildcards.case, output[0])


def supercell_table(input, output, params, wildcards, log):
    from kirigami.models import supercell

    with log_to(log[0]):
        supercell.gather(_records(input), params.cfg, output.csv, output.png[: -len(".png")])


def column_check(input, output, params, wildcards, log):
    from pathlib import Path

    from kirigami.models import column

    with log_to(log[0]):
        column.check_design(params.cfg, wildcards.name, input.design, params.n_phi, Path(output.json).parent,
                            params.cfg["column"], rows=params.rows)


def superposition_figure(input, output, params, wildcards, log):
    from kirigami.plots import column as fig

    with log_to(log[0]):
        fig.plot_superposition(params.names, input.csvs, input.jsons, input.targets, output.png, output.pdf)


def shape_names(rules, designs_dir: str) -> list[str]:
    """Names ``<name>`` of the rules' literal outputs ``<designs_dir>/<name>/shape.vtp`` (the render rule's designs)."""
    import re

    pat = re.compile(re.escape(designs_dir.rstrip("/")) + r"/([^/{}]+)/shape\.vtp$")
    return [m.group(1) for r in rules for o in r.output if (m := pat.match(str(o)))]
