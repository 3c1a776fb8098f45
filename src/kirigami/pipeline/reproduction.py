"""The reproduction report of ``make reproduce``: every recomputed table and record against the committed one.

``make reproduce`` reruns the whole study from scratch (``snakemake --forceall``) and then runs::

    python -m kirigami.pipeline.reproduction [--reference HEAD | --reference-dir DIR] [--results results]
                                             [--out results/reproduction.json]

which compares every CSV table and JSON record under ``results/`` (the figures, fields, logs, benchmark
timings and ``provenance.json`` are not results to compare) with the reference: the committed version
(``git show REV:results/...``) or a folder.  The comparison (:mod:`kirigami.checks.reproduction`) uses
the tolerance of the config's ``reproduction`` section.  The report holds, per table, the largest
absolute and relative difference of every column; per record, the largest differences and the faults;
per design, its objective and FE distances now and committed; and the tally by kind.  It prints the
one-line verdict and exits 1 when anything is out of tolerance (or missing), 0 otherwise.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import yaml

from kirigami.checks.reproduction import (BY_DISTANCES, DESIGN_DISTANCES, DESIGN_TABLES, Tolerance, compare_record,
                                          compare_table, distances_agree, kind_of, table_distances_agree, tally,
                                          verdict)
from kirigami.files import write_json

#: folders and files under results/ that hold no compared values
NOT_COMPARED = ("figures/", "fields/", "logs/", "benchmarks/", "meshes/")
NOT_COMPARED_FILES = ("provenance.json", "reproduction.json")
#: the summary keys a design's entry in the report quotes, now and committed
DESIGN_KEYS = ("objective", *DESIGN_DISTANCES)


def compared_file(rel: str) -> bool:
    """A results-relative path whose values the report compares (CSV tables, JSON records)."""
    return (rel.endswith((".csv", ".json")) and not rel.startswith(NOT_COMPARED)
            and rel not in NOT_COMPARED_FILES)


class GitReference:
    """The results committed at ``rev`` (``git ls-tree`` / ``git show``), read from the repository of ``results``."""

    def __init__(self, results: Path, rev: str = "HEAD"):
        self.rev = rev
        self.cwd = Path(results).resolve()          # git runs here once, to find the repository's top
        self.cwd = Path(self._git("rev-parse", "--show-toplevel").decode().strip())
        self.prefix = Path(results).resolve().relative_to(self.cwd).as_posix()
        self.commit = self._git("rev-parse", rev).decode().strip()

    def _git(self, *args: str) -> bytes:
        out = subprocess.run(["git", *args], cwd=self.cwd, capture_output=True)
        if out.returncode != 0:
            raise RuntimeError(f"git {' '.join(args)}: {out.stderr.decode().strip()}")
        return out.stdout

    def files(self) -> list[str]:
        """Every file under results/ at ``rev``, relative to results/."""
        names = self._git("ls-tree", "-r", "--name-only", self.rev, "--", self.prefix).decode().splitlines()
        return sorted(n[len(self.prefix) + 1:] for n in names)

    def read(self, rel: str) -> bytes:
        return self._git("show", f"{self.rev}:{self.prefix}/{rel}")

    def describe(self) -> dict:
        return {"kind": "git", "rev": self.rev, "commit": self.commit}


class FolderReference:
    """The results in a folder (a copy of an earlier run)."""

    def __init__(self, folder: Path):
        self.folder = Path(folder)

    def files(self) -> list[str]:
        return sorted(p.relative_to(self.folder).as_posix() for p in self.folder.rglob("*") if p.is_file())

    def read(self, rel: str) -> bytes:
        return (self.folder / rel).read_bytes()

    def describe(self) -> dict:
        return {"kind": "folder", "folder": str(self.folder)}


def design_entry(computed: bytes, reference: bytes) -> dict:
    """``{key: {"computed", "committed"}}`` of :data:`DESIGN_KEYS` in a design's ``summary.json``."""
    a, b = json.loads(computed), json.loads(reference)
    return {k: {"computed": a.get(k), "committed": b.get(k)} for k in DESIGN_KEYS if k in a or k in b}


def compare_results(results: Path, reference, tol: Tolerance) -> dict:
    """The report: every compared file of ``reference`` against its recomputed version under ``results``."""
    files, designs = {}, {}
    for rel in filter(compared_file, reference.files()):
        now = Path(results) / rel
        if not now.is_file():
            files[rel] = {"ok": False, "faults": ["not recomputed: the file is missing"]}
            continue
        computed, ref = now.read_bytes(), reference.read(rel)
        try:
            files[rel] = (compare_table if rel.endswith(".csv") else compare_record)(computed, ref, tol)
        except ValueError as e:  # unreadable JSON or CSV: reported, not raised
            files[rel] = {"ok": False, "faults": [f"unreadable: {e}"]}
        if rel.startswith("designs/") and rel.endswith("/summary.json") and "leaves" in files[rel]:
            designs[rel.split("/")[1]] = {"ok": files[rel]["ok"], **design_entry(computed, ref),
                                          "distances_agree": distances_agree(json.loads(computed), json.loads(ref), tol)}
        if rel in DESIGN_TABLES and not files[rel]["ok"] and "columns" in files[rel]:
            files[rel]["distances_agree"] = table_distances_agree(computed, ref, tol)
    by_distances = frozenset([name for name, d in designs.items() if d["distances_agree"]]
                             + [rel for rel, f in files.items() if f.get("distances_agree")])
    counts = tally(files, by_distances)
    ok = all(f["ok"] or within_design_tolerance(rel, by_distances) for rel, f in files.items())
    return {"ok": ok, "verdict": verdict(counts, tol), "reference": reference.describe(),
            "tolerance": {"rtol": tol.rtol, "atol": tol.atol, "rule": "|computed - committed| <= atol + rtol |committed|",
                          "design_distance_mm": tol.design_mm,
                          "design_rule": "or, for a design (or a table of designs), every distance of its summary "
                                         "(its rows) to its target within "
                                         "design_distance_mm"},
            "counts": counts, "designs": designs, "files": files}


def within_design_tolerance(rel: str, by_distances: frozenset[str]) -> bool:
    """Whether ``rel`` is a file of a design, or a table of designs, reproduced by its distances to the target."""
    kind, unit = kind_of(rel)
    return kind in BY_DISTANCES and unit in by_distances


def out_of_tolerance(report: dict) -> list[str]:
    """``file: column`` (or ``file: key``) of every value out of tolerance, for the terminal."""
    lines = []
    by_distances = frozenset(u for k in BY_DISTANCES for u in report["counts"].get(k, {}).get("by_distances", []))
    for rel, rec in report["files"].items():
        if rec["ok"] or within_design_tolerance(rel, by_distances):
            continue
        for c, v in rec.get("columns", {}).items():
            if not v["ok"]:
                lines.append(f"{rel}: column {c}: " + (f"max abs diff {v['max_abs_diff']:.3g}, max rel diff "
                                                       f"{v['max_rel_diff']:.3g}" if "max_abs_diff" in v
                                                       else f"{v['cells_differing']} cells differ"))
        lines += [f"{rel}: {f}" for f in rec.get("faults", [])]
    return lines


def tolerance_from_config(path: Path | None) -> Tolerance:
    """The ``reproduction`` section of the config at ``path`` (defaults when absent)."""
    section = (yaml.safe_load(Path(path).read_text()) or {}).get("reproduction", {}) if path else {}
    names = {"rtol": "rtol", "atol": "atol", "design_distance_mm": "design_mm"}
    return Tolerance(**{names[k]: float(v) for k, v in section.items() if k in names})


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m kirigami.pipeline.reproduction",
                                description="Compare the recomputed results with the committed ones.")
    p.add_argument("--results", default="results", help="the recomputed results folder (default: results)")
    p.add_argument("--reference", default="HEAD", help="git revision of the committed results (default: HEAD)")
    p.add_argument("--reference-dir", help="compare with the results in this folder instead of git")
    p.add_argument("--config", default="config.yaml", help="config with the 'reproduction' tolerances")
    p.add_argument("--out", help="report path (default: RESULTS/reproduction.json)")
    args = p.parse_args(argv)
    results = Path(args.results)
    reference = FolderReference(Path(args.reference_dir)) if args.reference_dir else GitReference(results, args.reference)
    config = Path(args.config) if Path(args.config).is_file() else None
    report = compare_results(results, reference, tolerance_from_config(config))
    write_json(Path(args.out) if args.out else results / "reproduction.json", report)
    for line in out_of_tolerance(report)[:50]:
        print(f"out of tolerance: {line}")
    print(report["verdict"] if report["ok"] else report["verdict"].replace("reproduced:", "NOT reproduced:"))
    return 0 if report["ok"] else 1


if __name__ == "__main__":
    sys.exit(main())
