#!/bin/sh
# Mark the committed results of a fresh checkout current, once (make setup, make state).
#
# A fresh checkout gives every file the checkout time and has no Snakemake records (.snakemake/), so
# Snakemake would see results older than their scripts and could not see a config change.  On a clean
# tree with no records yet, `snakemake --touch --forceall` marks every output up to date in the DAG's
# order and records each job's params, code and inputs (about 20 s; nothing is recomputed).
# `make reproduce` is the check that the committed results do belong to the committed code.
#
# SNAKEMAKE: the snakemake to run (default: .venv/bin/snakemake).  Run from the project's root.
set -eu
SNAKEMAKE="${SNAKEMAKE:-.venv/bin/snakemake}"
if [ -d .snakemake/metadata ] && [ -n "$(ls -A .snakemake/metadata)" ]; then
    echo "make setup: Snakemake records exist here already; the results' state is left as it is"
elif [ -n "$(git status --porcelain --untracked-files=no -- . 2>/dev/null)" ]; then
    echo "make setup: tracked files are modified; not marking the committed results current (snakemake decides)"
else
    echo "make setup: marking the committed results current (snakemake --touch --forceall; nothing recomputed)"
    "$SNAKEMAKE" --touch --forceall -c1 -q > /dev/null
fi
mkdir -p .snakemake
touch .snakemake/kirigami-known-state
