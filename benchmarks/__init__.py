"""On-demand benchmarks (``python -m benchmarks`` or ``make bench``); never part of the tests."""
