"""One pending re-evaluation timer in Snakemake's job scheduler, not one more per finished job.

Snakemake 9's ``JobScheduler`` (with its default job rate limit, ``--max-jobs-per-timespan
100/1s``) ends every pass of its scheduling loop by arming a ``threading.Timer`` one rate-limit
window long, whose firing starts the next pass (``_schedule_reevalutation``).  A pass started
by anything else (a job's end) arms one more, so every finished job adds a chain of timers that
never ends: after ``n`` jobs the scheduler re-selects ``n`` times a window, each time a ``stat``
of every ready job's inputs.  The study's run from scratch spent a quarter of one of its two
cores there (docs/model.md section 10).

:func:`coalesce_reevaluation_timers` replaces the method by one that arms a timer only when
none is pending.  A pending timer fires no later than the one it stands for would have, so no
wake-up is lost: the loop still re-evaluates within one window of every pass, as before.
:func:`coalesce_unless_disabled` is what a Snakefile calls: the patch, unless the environment
variable :data:`SWITCH` is ``as-is`` (for comparisons).
"""

from __future__ import annotations

import logging
import os
import threading

from snakemake.scheduling.job_scheduler import JobScheduler

log = logging.getLogger("kirigami")

_PATCHED = "_kirigami_one_timer"
#: the environment variable that, set to ``as-is``, leaves Snakemake's timers as they are
SWITCH = "KIRIGAMI_SNAKEMAKE_TIMERS"


def _one_pending_timer(self, delay) -> None:
    """Arm ``threading.Timer(delay, release)`` unless a timer armed here is still pending."""
    with self._kirigami_timer_lock:
        if self._kirigami_timer_pending:
            return
        self._kirigami_timer_pending = True

    def fire():
        with self._kirigami_timer_lock:
            self._kirigami_timer_pending = False
        self._open_jobs.release()

    threading.Timer(delay, fire).start()


def coalesce_reevaluation_timers(scheduler_class=JobScheduler) -> bool:
    """Patch ``scheduler_class`` (Snakemake's ``JobScheduler`` by default) to keep one pending timer.

    Returns whether the class has the patched method now; a Snakemake without
    ``_schedule_reevalutation`` or ``_open_jobs`` is left alone (logged), so a later release that
    renames them runs unpatched rather than broken.
    """
    if getattr(scheduler_class, _PATCHED, False):
        return True
    original = getattr(scheduler_class, "_schedule_reevalutation", None)
    init = scheduler_class.__init__
    if original is None or "_open_jobs" not in init.__code__.co_names:
        log.info("Snakemake's scheduler has no _schedule_reevalutation/_open_jobs: timers left as they are")
        return False

    def __init__(self, *args, **kwargs):
        self._kirigami_timer_lock = threading.Lock()
        self._kirigami_timer_pending = False
        init(self, *args, **kwargs)

    scheduler_class.__init__ = __init__
    scheduler_class._schedule_reevalutation = _one_pending_timer
    setattr(scheduler_class, _PATCHED, True)
    return True


def coalesce_unless_disabled() -> bool:
    """:func:`coalesce_reevaluation_timers` on Snakemake's scheduler unless :data:`SWITCH` is ``as-is``."""
    return os.environ.get(SWITCH) != "as-is" and coalesce_reevaluation_timers()
