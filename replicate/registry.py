"""The registry of commands that write outputs: each module exposes ``SPEC`` (a
:class:`~replicate.pipeline.FigureSpec`).

The paper's figures (and the project's own figure comparing the models) live in
:mod:`replicate.figures`; the other commands (single solves, curves, fold curves, the
landscape, the ledger, the accuracy and stress studies, ...) in :mod:`replicate.commands`. The
CLI builds one subcommand per module of :data:`MODULES`, in this order; ``replicate all`` runs
those whose spec is ``in_all``, in this order too. Modules are imported lazily so that
``replicate --help`` stays fast.
"""

from __future__ import annotations

from importlib import import_module

from .pipeline import FigureSpec

#: Modules under ``replicate``: the figures in the order ``replicate all`` runs them, then the
#: commands, ``in_all`` ones first.
MODULES: list[str] = [
    "figures.fig2", "figures.fig3", "figures.fig4", "figures.fig5", "figures.fig6",
    "figures.fig7", "figures.fig8", "figures.figs1", "figures.models",
    "commands.landscape", "commands.thermal", "commands.claims", "commands.solve",
    "commands.pull", "commands.continue_", "commands.folds", "commands.crosscheck",
    "commands.accuracy", "commands.stress",
]


def specs() -> list[FigureSpec]:
    """Every spec, in the order of :data:`MODULES`."""
    package = __name__.rpartition(".")[0]
    return [import_module(f"{package}.{m}").SPEC for m in MODULES]


def spec_named(name: str) -> FigureSpec | None:
    """The spec called ``name`` (not an alias) if its module is named after it (``continue``:
    ``commands.continue_``), importing that module only; None otherwise (:func:`specs` then
    finds it, at the cost of importing every command)."""
    package = __name__.rpartition(".")[0]
    for m in MODULES:
        if m.rpartition(".")[2].rstrip("_") == name.lower():
            spec = import_module(f"{package}.{m}").SPEC
            return spec if spec.name == name else None
    return None


def registry() -> list[FigureSpec]:
    """The specs ``replicate all`` runs (the paper's figures and the extensions), in order."""
    return [s for s in specs() if s.in_all]


__all__ = ["MODULES", "registry", "spec_named", "specs"]
