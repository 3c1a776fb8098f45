"""Entry points of the Snakemake rules: each turns a rule's files and wildcards into one call.

A rule's ``run:`` is a single line, ``kw.<rule>(input, output, params, wildcards, log)``;
here the wildcards become numbers, the rule's log receives the progress lines,
and the stage function of the package does the work.
"""

from __future__ import annotations

import json

from .logs import log_to


def _records(paths) -> list[dict]:
    out = []
    for p in paths:
        with open(p) as f:
            out.append(json.load(f))
    return out


def cell_mesh(input, output, params, wildcards, log):
    from . import cell, mesh

    with log_to(log[0]):
        mesh.save_mesh(output[0], cell.build_mesh(params.cfg, float(wildcards.H), float(wildcards.d)))


def mesh_convergence(input, output, params, wildcards, log):
    from . import convergence

    mc = params.cfg["mesh_convergence"]
    with log_to(log[0]):
        convergence.run(params.cfg, mc["cells"], mc["factors"], output.csv)


def cell_point(input, output, params, wildcards, log, vtu=False, k_factor=None):
    from . import cell

    with log_to(log[0]):
        out_json = output.json if vtu else output[0]
        cell.run_point(params.cfg, float(wildcards.H), float(wildcards.d), input[0], out_json,
                       vtu_path=output.vtu if vtu else None, k_factor=k_factor)


def cell_field(input, output, params, wildcards, log):
    cell_point(input, output, params, wildcards, log, vtu=True)


def cell_point_fitted(input, output, params, wildcards, log):
    with open(input.fit) as f:
        k = json.load(f)["k_factor"]
    cell_point([input.mesh], output, params, wildcards, log, k_factor=k)


def cell_table(input, output, params, wildcards, log):
    from . import cell
    from .figures import cell as fig

    with log_to(log[0]):
        cell.gather_table(_records(input), output.csv)
        if "png" in output.keys():
            fig.plot_cell_strains(output.csv, output.png, output.pdf, title_suffix=params.get("title_suffix", ""))


def fig2a(input, output, params, wildcards, log):
    from .figures import cell as fig

    with log_to(log[0]):
        fig.plot_cell_strains(input[0], output.png, output.pdf)


def geometry_figure(input, output, params, wildcards, log):
    from .figures import geometry as fig

    with log_to(log[0]):
        fig.plot_geometry_from_config(params.cfg, output.png, output.pdf)


def k_sensitivity_point(input, output, params, wildcards, log):
    from . import calibration

    with log_to(log[0]):
        calibration.sensitivity_point(params.cfg, float(wildcards.H), float(wildcards.d), wildcards.law,
                                      float(wildcards.k), input[0], output[0])


def k_sensitivity(input, output, params, wildcards, log):
    from . import calibration
    from .figures import sensitivity as fig

    with log_to(log[0]):
        calibration.sensitivity_table(_records(input), output.csv)
        fig.plot_k_sensitivity(output.csv, output.png, output.pdf)


def k_calibration(input, output, params, wildcards, log):
    from . import calibration

    with log_to(log[0]):
        calibration.fit_k_factor(params.cfg, input[0], output[0])


def ring_point(input, output, params, wildcards, log, vtu=False):
    from . import ring

    with log_to(log[0]):
        ring.run_point(params.cfg, float(wildcards.d), output.json if vtu else output[0], vtu_path=output.vtu if vtu else None)


def ring_field(input, output, params, wildcards, log):
    ring_point(input, output, params, wildcards, log, vtu=True)


def ring_table(input, output, params, wildcards, log):
    from . import ring
    from .figures import ring as fig

    with log_to(log[0]):
        ring.gather_table(_records(input.rings), input.cells, params.H_over_L, output.csv)
        fig.plot_ring(output.csv, output.png, output.pdf)


def design(input, output, params, wildcards, log):
    from pathlib import Path

    from . import design as kdesign

    spec = params.spec
    with log_to(log[0]):
        kdesign.run_design(wildcards.name, input.target, spec["kind"], spec["rows"], spec["n_phi"], params.cfg,
                           Path(output.design).parent, output.png[: -len(".png")], input.cell_table,
                           input.get("ring_table"))


def jar_resolution(input, output, params, wildcards, log):
    from . import design as kdesign

    with log_to(log[0]):
        kdesign.resolution_study(input.target, input.cell_table, params.cfg, output.csv, output.png[: -len(".png")])
