"""Membrane shapes in the r-z plane (nm): one meridian mirrored about the axis."""

from __future__ import annotations

import numpy as np


def draw_shape(ax, r_nm: np.ndarray, z_nm: np.ndarray, **kwargs) -> None:
    """The axisymmetric meridian in the r-z plane, mirrored about the axis, equal aspect."""
    (line,) = ax.plot(r_nm, z_nm, **kwargs)
    kwargs.pop("label", None)
    kwargs["color"] = line.get_color()
    ax.plot(-r_nm, z_nm, **kwargs)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("r (nm)")
    ax.set_ylabel("z (nm)")
