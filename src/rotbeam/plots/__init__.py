"""Figures. Matplotlib is imported here only, on use, with the Agg backend.

One module per analysis; each function takes result objects and returns a
``matplotlib.figure.Figure`` (save it with :func:`rotbeam.io.save_figure`).
"""

from __future__ import annotations


def pyplot():
    """``matplotlib.pyplot`` on the non-interactive Agg backend."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt
