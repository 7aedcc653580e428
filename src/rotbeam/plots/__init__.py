"""Figures, drawn with Matplotlib's object-oriented API only.

One module per analysis; each function takes result objects and returns a
``matplotlib.figure.Figure`` that is not registered with ``pyplot``, so rotbeam never
selects or switches the user's backend (``import rotbeam.plots`` does not even import
Matplotlib). Save a figure with :func:`rotbeam.io.save_figure` (PNG through Agg, SVG),
or attach it to a GUI canvas yourself. Colours, line styles and markers of the models
come from one table, :mod:`rotbeam.plots.style`.
"""

from __future__ import annotations

from typing import Any

__all__ = ["new_figure"]


def new_figure(**kwargs: Any) -> Any:
    """A Matplotlib figure outside pyplot (no backend involved).

    Parameters
    ----------
    **kwargs
        Passed to ``matplotlib.figure.Figure`` (e.g. ``figsize`` in inches).

    Returns
    -------
    matplotlib.figure.Figure
        The new figure.
    """
    from matplotlib.figure import Figure

    return Figure(**kwargs)
