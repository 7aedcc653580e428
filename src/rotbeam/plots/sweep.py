"""Quick-look figure of a sweep's results: one variable against one axis, per hue."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ..errors import InputError
from . import new_figure
from .style import line_kw

__all__ = ["plot_sweep", "select_line_data"]


def _label(var: Any, name: str) -> str:
    units = var.attrs.get("units", "")
    return f"{name} [{units}]" if units and units != "1" else name


def select_line_data(
    ds, *, x: str, y: str, hue: str | None = None, select: Mapping[str, Any] | None = None
):
    """``ds[y]`` reduced to dims ``(hue, x)`` or ``(x,)``, and notes on what was chosen.

    Every other dimension is fixed: by ``select`` (nearest value for numbers), or --
    when it has several values and none was selected -- at its first value, which
    the notes say.
    """
    if y not in ds.data_vars:
        raise InputError(
            f"y: {y!r} is not a variable of the results (variables: "
            f"{', '.join(sorted(ds.data_vars))})"
        )
    da = ds[y]
    for name, what in ((x, "x"), (hue, "hue")):
        if name is not None and name not in da.dims:
            raise InputError(
                f"{what}: {name!r} is not a dimension of {y} (dimensions: {', '.join(da.dims)})"
            )
    if hue is not None and hue == x:
        raise InputError("hue: must differ from x")
    select = dict(select or {})
    notes = []
    for dim in list(da.dims):
        if dim in (x, hue):
            select.pop(dim, None)
            continue
        if dim in select:
            value = select.pop(dim)
            coord = da[dim]
            if coord.dtype.kind in "fiu":
                try:
                    value = float(value)
                except ValueError:
                    raise InputError(f"sel: {dim}={value!r} is not a number") from None
                da = da.sel({dim: value}, method="nearest")
            else:
                if value not in coord.values:
                    raise InputError(
                        f"sel: {dim}={value!r} not in {', '.join(map(str, coord.values))}"
                    )
                da = da.sel({dim: value})
        elif da.sizes[dim] == 1:
            da = da.isel({dim: 0})
        else:
            notes.append(
                f"{dim}: {da.sizes[dim]} values, showing the first, {dim} = "
                f"{da[dim].values[0]} (choose with --sel {dim}=VALUE)"
            )
            da = da.isel({dim: 0})
    if select:
        raise InputError(
            f"sel: {next(iter(select))!r} is not a dimension of {y} "
            f"(dimensions: {', '.join(ds[y].dims)})"
        )
    fixed = {d: da[d].values.item() for d in da.coords if d not in da.dims and d in ds.dims}
    return da, notes, fixed


def plot_sweep(
    ds, *, x: str, y: str, hue: str | None = None, select: Mapping[str, Any] | None = None
):
    """Line plot of variable ``y`` versus axis ``x``, one line per ``hue`` value.

    Returns ``(figure, notes)``; points without a value (status not ok) are gaps.
    """
    da, notes, fixed = select_line_data(ds, x=x, y=y, hue=hue, select=select)
    fig = new_figure(figsize=(6, 4.2))
    ax = fig.subplots()
    if hue is None:
        ax.plot(da[x].values, da.transpose(x).values, lw=1.6)
    else:
        da = da.transpose(hue, x)
        for value, row in zip(da[hue].values, da.values):
            style = line_kw(str(value)) if hue == "model" else {}
            ax.plot(da[x].values, row, lw=1.6, label=f"{hue} = {value}", **style)
        ax.legend(fontsize=8)
    ax.set_xlabel(_label(ds[x], x))
    ax.set_ylabel(_label(ds[y], y))
    ax.grid(alpha=0.3)
    if np.all(np.isnan(da.values)):
        notes.append(f"{y}: no point of the selection has a value")
    title = ", ".join(
        f"{k} = {v:g}" if isinstance(v, float) else f"{k} = {v}" for k, v in fixed.items()
    )
    long = ds[y].attrs.get("long_name", y)
    ax.set_title(f"{long}\n{title}" if title else long, fontsize=9)
    return fig, notes
