"""Figures of the study: one module per stage, each function taking results (frames, dicts, arrays) and
returning a matplotlib Figure; the pipeline saves it (:func:`kirigami.pipeline.figure_files.save_figure`)."""
