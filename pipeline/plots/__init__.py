"""Figures of the pipeline, one module per figure family.

Every builder returns a plain :class:`matplotlib.figure.Figure` (not ``pyplot``: no figure
manager, nothing to close; ``savefig`` draws with Agg). Only the figure stages and the report
import this package, so that the compute stages never import matplotlib.
"""
