"""Run every benchmark and write results/benchmarks/benchmarks.json."""

from . import cell_solve, ring_solve

if __name__ == "__main__":
    cell_solve.main()
    ring_solve.main()
