"""Wall time of one ring solve (8 cells, one stiff) at the default mesh."""

from kirigami.models import ring

from .common import default_config, record, summary, timed


def main(d1_over_L: float = 0.04, repeats: int = 1) -> dict:
    cfg = default_config()
    times = []
    for _ in range(max(1, repeats)):
        t, rec = timed(ring.solve_ring, cfg, d1_over_L)
        times.append(t)
    t = sorted(times)[(len(times) - 1) // 2]
    out = {"ring_solve_s": t, "ring_solve_s_stats": summary(times), "ring_solve_unknowns": rec["unknowns"], "ring_solve_newton_iterations": rec["newton_iterations"],
           "ring_solve_delta1_over_L": d1_over_L, "ring_solve_setup_s": rec["setup_s"], "ring_solve_timing": rec["timing"]}
    print(f"ring solve d={d1_over_L}: median {t:.1f} s of {len(times)} ({rec['unknowns']} unknowns, {rec['newton_iterations']} Newton iterations)")
    record(out)
    return out


if __name__ == "__main__":
    main()
