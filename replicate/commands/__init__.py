"""The commands that write outputs but are not figures of the paper: a single solve, a traced
curve (``continue``), fold curves and the cusp, the AUTO-07p cross-check, force-extension
curves, the energy landscape, the claims ledger, the accuracy and stress studies. One module
each, exposing ``SPEC`` (a :class:`~replicate.pipeline.FigureSpec`); the registry of every
command is :mod:`replicate.registry`.
"""
