"""Layer 9, what the Snakemake rules call: one module per stage (``cells``, ``ring``, ``sensitivity``, ``strip``,
``design``, ``removal``, ``column``, ``render``) with one function per rule, named as the rule and taking
Snakemake's object (``step.run`` calls it from ``workflow/scripts/<stage>.py``).  A function reads its inputs,
builds the typed parameters from the config sections, computes, writes its outputs atomically and saves figures
(``step.save_figure``).  The only layer that imports both the compute layers and ``plots``; below ``cli``."""
