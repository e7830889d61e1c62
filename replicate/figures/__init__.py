"""The figures: the paper's (Figs 2-8, S1) and the project's model comparison. One module each,
exposing ``SPEC`` (a :class:`~replicate.pipeline.FigureSpec`); ``shapes`` is the shape-grid
figure that Figs 3 and 4 share. What they compute comes from :mod:`replicate.series`,
:mod:`replicate.rows` and :mod:`replicate.branches`, what they draw from
:mod:`replicate.drawing`. The registry of every command is :mod:`replicate.registry`.
"""
