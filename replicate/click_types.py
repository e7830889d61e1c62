"""The click parameter type of every number given on the command line (the option layer of
:class:`replicate.pipeline.Option` and the commands the CLI defines itself)."""

from __future__ import annotations

import contextlib

import click

from .model import check_number


class Number(click.ParamType):
    """A number given on the command line, checked by the package's one range check
    (:func:`replicate.model.check_number`): a finite real (never NaN or +-inf, which click's
    FloatRange lets through), an integer where asked, within ``low``..``high`` (closed ends
    unless ``low_open`` / ``high_open``; ``None``: unbounded). Bad input is a
    :class:`~replicate.model.ParameterError` naming the option: one line, exit status 2."""

    def __init__(self, low: float | None = None, high: float | None = None,
                 integer: bool = False, low_open: bool = False, high_open: bool = False):
        self.low, self.high, self.integer = low, high, integer
        self.low_open, self.high_open = low_open, high_open
        self.name = "integer" if integer else "float"

    def convert(self, value, param, ctx):
        flag = param.opts[0] if param is not None and param.opts else "value"
        if isinstance(value, str):
            with contextlib.suppress(ValueError):  # not a number: check_number says so
                value = float(value)
        return check_number(flag, value, self.low, self.high, integer=self.integer,
                            low_open=self.low_open, high_open=self.high_open)
