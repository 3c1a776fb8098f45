"""The sparse direct solvers on one default cell tangent: factorisation + solve, and the residual.

SuperLU (two orderings) and PARDISO (the project's settings, and pypardiso's
defaults, which add two steps of iterative refinement).  UMFPACK and CHOLMOD
(scikit-umfpack, scikit-sparse) have no wheels on the package index for this
platform, so they are not in the comparison.
"""

import time

import numpy as np
import scipy.sparse.linalg as spla

from kirigami.models import cell
from kirigami.fem import linsolve

from .common import default_config, record, summary


def _times(fn, repeats: int = 3) -> tuple[list[float], np.ndarray]:
    times, x = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        x = fn()
        times.append(time.perf_counter() - t0)
    return times, x


def main(H_over_L: float = 1.0, d1_over_L: float = 0.10, repeats: int = 3) -> dict:
    cfg = default_config()
    problem = cell.cell_problem(cfg, cell.build_mesh(cfg, H_over_L, d1_over_L))
    z = problem.z0.copy()
    z[problem.macro] = [1.08, 0.0, 1.06]
    _, r, K = problem.assemble(z, 1.0)
    full = K.full().tocsc()
    b = -r
    cases = {}
    for order in ("MMD_AT_PLUS_A", "COLAMD"):
        cases[f"superlu_{order}"] = lambda o=order: spla.splu(full, permc_spec=o).solve(b)
    if linsolve.HAVE_PARDISO:
        U = K.upper
        ours = linsolve.Pardiso(U.indptr, U.indices)
        ours.analyse(U.data)

        def pardiso_project():
            ours.factor(U.data)
            return ours.solve(b)

        cases["pardiso_project (factor + solve, analysis done once)"] = pardiso_project
        import pypardiso

        default = pypardiso.PyPardisoSolver(mtype=-2)
        default.set_phase(11)
        default._call_pardiso(U, b)

        def pardiso_defaults():
            default.set_phase(23)
            return default._call_pardiso(U, b)

        cases["pardiso_pypardiso_defaults (factor + solve)"] = pardiso_defaults
    out = {}
    for name, fn in cases.items():
        times, x = _times(fn, repeats)
        res = float(np.linalg.norm(K @ x - b) / np.linalg.norm(b))
        out[name] = {"seconds": min(times), **summary(times), "relative_residual": res}
        print(f"{name}: best {min(times) * 1e3:.0f} ms, median {out[name]['median'] * 1e3:.0f} ms "
              f"[{min(times) * 1e3:.0f}, {max(times) * 1e3:.0f}], n = {len(times)}, relative residual {res:.1e}")
    record({"linear_solvers": out, "linear_solvers_unknowns": problem.n,
            "linear_solvers_how": "seconds: the best of n; median, min, max over the n repeats"})
    return out


if __name__ == "__main__":
    main()
