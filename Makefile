# make reproduce : set up .venv and run the whole study (snakemake -c2)
# make test      : set up .venv and run the tests, a dry run and a smoke run of the workflow
# make bench     : the benchmarks (on demand; figures to results/benchmarks/)
VENV    := .venv
PY      := $(VENV)/bin/python
STAMP   := $(VENV)/.installed
SMOKE   := smoke_out

.PHONY: setup reproduce test bench clean-smoke

# constraints.txt pins every package at the version the project is tested with (Linux x86_64,
# Python 3.11); `make setup` installs through it.  After a deliberate upgrade inside .venv,
# `make constraints` rewrites it from the venv (pip freeze, without the editable kirigami itself).
$(STAMP): pyproject.toml constraints.txt
	test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -c constraints.txt -e ".[test,bench,cluster]"
	touch $(STAMP)

setup: $(STAMP)

.PHONY: constraints
constraints:
	$(PY) -m pip freeze --exclude-editable | LC_ALL=C sort > constraints.txt.new
	mv constraints.txt.new constraints.txt

reproduce: $(STAMP)
	$(VENV)/bin/snakemake -c2

test: $(STAMP)
	$(VENV)/bin/pytest -q -n 2
	$(VENV)/bin/snakemake -n -q
	rm -rf $(SMOKE)
	$(VENV)/bin/snakemake -c2 --configfile tests/smoke.yaml --forceall -q
	$(PY) -c "import pandas as pd; t = pd.read_csv('$(SMOKE)/tables/cell_strains.csv'); assert t.converged.all(), t; print(t)"

bench: $(STAMP)
	$(PY) -m benchmarks --write

clean-smoke:
	rm -rf $(SMOKE)
