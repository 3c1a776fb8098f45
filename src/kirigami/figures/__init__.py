"""Figures of the study: one module per stage, each writing its PNG and PDF."""
