"""Layer 9, what the Snakemake rules call: one module per stage (``cells``, ``ring``, ``sensitivity``, ``strip``,
``supercells``, ``design``, ``removal``, ``column``, ``render``, and ``figures``, the figure rules of the sweep
stages) with one function per rule, named as the rule and taking
Snakemake's object (``step.run`` calls it from ``workflow/scripts/<stage>.py``).  A function reads its inputs,
builds the typed parameters from the config sections, computes, writes its outputs atomically and saves figures
(``figure_files.save_figure``).  The only layer that imports both the compute layers and ``plots``; below ``cli``."""
