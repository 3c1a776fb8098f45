"""Run every benchmark and write results/benchmarks/benchmarks.json (``--full-study`` adds the whole study)."""

import sys

from . import cell_solve, fe_loop, felupe_compare, ring_solve, scaling, solvers

if __name__ == "__main__":
    cell_solve.main()
    felupe_compare.main()
    solvers.main()
    scaling.main()
    ring_solve.main()
    fe_loop.main()
    if "--full-study" in sys.argv[1:]:
        from . import full_study

        full_study.main()
