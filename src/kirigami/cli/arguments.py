"""What every subcommand's arguments share: bounded integers, the usage error."""

from __future__ import annotations

import argparse


class UsageError(ValueError):
    """A command-line request that cannot run; the message says why."""


def bounded_int(minimum: int, maximum: int = 500):
    """An argparse type: an integer in ``[minimum, maximum]`` (the config schema's range of the same quantity)."""
    def parse(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer (allowed: {minimum} to {maximum})") from None
        if v < minimum:
            raise argparse.ArgumentTypeError(f"{v} is below the minimum {minimum} (allowed: {minimum} to {maximum})")
        if v > maximum:
            raise argparse.ArgumentTypeError(f"{v} is above the maximum {maximum} (allowed: {minimum} to {maximum})")
        return v
    return parse
