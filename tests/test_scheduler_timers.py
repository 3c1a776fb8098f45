"""Snakemake's scheduler keeps one pending re-evaluation timer (``kirigami.pipeline.scheduler_timers``)."""

import threading
import time

from kirigami.pipeline.scheduler_timers import coalesce_reevaluation_timers


class Scheduler:
    """The two things of Snakemake's ``JobScheduler`` the patch touches: the loop's semaphore and its timer."""

    def __init__(self):
        self._open_jobs = threading.Semaphore(0)

    def _schedule_reevalutation(self, delay):
        threading.Timer(delay, lambda: self._open_jobs.release()).start()


def releases(scheduler, wait=0.3):
    time.sleep(wait)
    n = 0
    while scheduler._open_jobs.acquire(blocking=False):
        n += 1
    return n


def test_unpatched_scheduler_arms_a_timer_per_pass():
    s = Scheduler()
    for _ in range(3):
        s._schedule_reevalutation(0.05)
    assert releases(s) == 3


def test_patched_scheduler_keeps_one_timer_and_loses_no_wake_up():
    class Patched(Scheduler):
        pass

    assert coalesce_reevaluation_timers(Patched) and coalesce_reevaluation_timers(Patched)  # idempotent
    s = Patched()
    for _ in range(3):  # three loop passes within one window: one wake-up
        s._schedule_reevalutation(0.05)
    assert releases(s) == 1
    s._schedule_reevalutation(0.05)  # a pass after the timer fired arms the next one
    assert releases(s) == 1
    assert releases(s, wait=0.1) == 0  # and nothing else is left running


def test_snakemakes_scheduler_is_the_one_patched():
    from snakemake.scheduling.job_scheduler import JobScheduler

    assert coalesce_reevaluation_timers(JobScheduler)
    assert JobScheduler._schedule_reevalutation.__module__ == "kirigami.pipeline.scheduler_timers"


def test_a_scheduler_without_the_timer_method_is_left_alone():
    class Other:
        def __init__(self):
            self.queue = []

    assert not coalesce_reevaluation_timers(Other)
    assert not hasattr(Other, "_schedule_reevalutation")
