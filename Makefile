# make reproduce : set up .venv and run the whole study (snakemake -c2)
# make test      : set up .venv and run the tests, a dry run and a smoke run of the workflow
# make bench     : the benchmarks (on demand; figures to results/benchmarks/)
VENV    := .venv
PY      := $(VENV)/bin/python
STAMP   := $(VENV)/.installed
SMOKE   := smoke_out

.PHONY: setup reproduce test bench clean-smoke

$(STAMP): pyproject.toml constraints.txt
	test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q -c constraints.txt -e ".[test,bench,cluster]"
	touch $(STAMP)

setup: $(STAMP)

reproduce: $(STAMP)
	$(VENV)/bin/snakemake -c2

test: $(STAMP)
	$(VENV)/bin/pytest -q
	$(VENV)/bin/snakemake -n -q
	rm -rf $(SMOKE)
	$(VENV)/bin/snakemake -c2 --configfile tests/smoke.yaml --forceall -q
	$(PY) -c "import pandas as pd; t = pd.read_csv('$(SMOKE)/tables/cell_strains.csv'); assert t.converged.all(), t; print(t)"

bench: $(STAMP)
	$(PY) -m benchmarks

clean-smoke:
	rm -rf $(SMOKE)
