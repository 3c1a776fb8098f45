# make reproduce : set up .venv, recompute the whole study from scratch (snakemake -c2 --forceall) and
#                  compare it with the committed results (results/reproduction.json; exit 1 if not reproduced)
# make test      : set up .venv, a dry run of the study (nothing to do) and the tests, among them a smoke run
#                  of every rule (tests/test_smoke.py)
# make bench     : the benchmarks (on demand; figures to results/benchmarks/)
VENV    := .venv
PY      := $(VENV)/bin/python
STAMP   := $(VENV)/.installed
# the tests' workers: the smoke run of every rule (tests/test_smoke.py) and the Slurm run start first and
# the rest fill in around them; one BLAS thread each (tests/conftest.py); glibc's malloc as a workflow job's
# (kirigami.pipeline.job_env)
PYTEST_JOBS ?= -n 3
# A fresh checkout's files all get the checkout time, so Snakemake would see some committed results as
# older than their inputs, and it has no record of the params and code that made them.  `make setup`
# declares the committed results current once (workflow/mark_current.sh: on a clean checkout with no
# Snakemake records yet, `snakemake --touch --forceall`); `make reproduce` then checks that claim.
STATE   := .snakemake/kirigami-known-state

.PHONY: setup state reproduce test bench

# constraints.txt pins every package at the version the project is tested with (Linux x86_64,
# Python 3.11); `make setup` installs through it.  After a deliberate upgrade inside .venv,
# `make constraints` rewrites it from the venv (pip freeze, without the editable kirigami itself).
# pip byte-compiles the installed modules one by one (about 40 s of the install's 70); compileall does it
# on every core (16 s on two).  Not left to the first imports: with PYTHONDONTWRITEBYTECODE set, every
# process would compile its imports again (13 s against 4.6 s for the figure stages' imports).
$(STAMP): pyproject.toml constraints.txt
	test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q --no-compile -c constraints.txt -e ".[test,bench,cluster]"
	$(PY) -m compileall -q -j 0 "$$($(PY) -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')" > /dev/null
	touch $(STAMP)

setup: $(STAMP) $(STATE)

state: $(STATE)

$(STATE): | $(STAMP)
	@SNAKEMAKE=$(VENV)/bin/snakemake sh workflow/mark_current.sh

.PHONY: constraints
constraints:
	$(PY) -m pip freeze --exclude-editable | LC_ALL=C sort > constraints.txt.new
	mv constraints.txt.new constraints.txt

# From scratch: every FE solve, design and figure is recomputed (--forceall), then compared with the
# committed results (git HEAD) within the config's `reproduction` tolerances.
reproduce: $(STAMP)
	$(VENV)/bin/snakemake -c2 --forceall
	$(PY) -m kirigami.pipeline.reproduction --reference HEAD --out results/reproduction.json

test: $(STAMP) $(STATE)
	$(VENV)/bin/snakemake -n -q
	$(PY) -m kirigami.pipeline.job_env $(VENV)/bin/pytest -q $(PYTEST_JOBS) --dist loadfile --no-loadscope-reorder

bench: $(STAMP)
	$(PY) -m benchmarks --write
