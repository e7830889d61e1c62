"""The figures: the paper's (Figs 2-8, S1) and the project's model comparison. One module each,
exposing ``SPEC`` (a :class:`~replicate.pipeline.FigureSpec`); ``common`` and ``shapes`` are what
several of them share. The registry of every command is :mod:`replicate.registry`.
"""
