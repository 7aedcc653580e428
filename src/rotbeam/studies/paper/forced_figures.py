"""The data of the paper's Figs. 13-15: forced response of PM, KM, KPM at Omega = 1.

One call computes one figure (one mode, three models) with the backbone of each model;
:func:`rotbeam.studies.paper.plots.plot_paper_figure` draws it. The paper gives neither the
forcing amplitude nor the frequency window, so both are documented choices:

* force ``F = 0.01 k1`` of the PM model (a static deflection of 1 % of l for PM, the
  same F for all three models so their curves are comparable);
* frequencies from 0.6 times the lowest to 1.6 times the highest linear frequency ratio
  ``sqrt(k1)`` of the models shown;
* undamped, as in the paper (both branches either side of each backbone), amplitudes up
  to ``max_amplitude``.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from ...blade.beam import TABLE2
from ...blade.description import Blade
from ...models.single import constant_speed_equation
from ...response import (
    BackboneResult,
    ContinuationOptions,
    ResponseCurve,
    backbone_hb,
    frequency_response,
)

__all__ = ["PAPER_MODELS", "PaperFigure", "paper_figure"]

PAPER_MODELS = ("PM", "KM", "KPM")
"""Models shown in Figs. 13-15."""


@dataclass(frozen=True, eq=False)
class PaperFigure:
    """Curves of one of Figs. 13-15 (mode 1, 2, 3 respectively).

    Parameters
    ----------
    mode : int
        Cantilever mode.
    speed_ratio : float
        Held hub speed ``Omega = theta_dot / omega_n`` (-).
    force : float
        Forcing amplitude ``F`` of eq. (40) (dimensionless).
    damping : float
        Viscous damping ratio ``zeta`` (-).
    freq_range : tuple of float
        Excitation-frequency window over omega_n.
    curves : dict of str to ResponseCurve
        Forced response per model.
    backbones : dict of str to BackboneResult
        Harmonic-balance backbone per model.
    """

    mode: int
    speed_ratio: float
    force: float
    damping: float
    freq_range: tuple[float, float]
    curves: dict[str, ResponseCurve] = field(repr=False)
    backbones: dict[str, BackboneResult] = field(repr=False)

    @property
    def status(self) -> str:
        ok = all(c.status == "ok" for c in self.curves.values()) and all(
            b.status == "ok" for b in self.backbones.values()
        )
        return "ok" if ok else "failed"

    @property
    def figure_number(self) -> int:
        return 12 + self.mode


def paper_figure(
    mode: int,
    *,
    models: tuple[str, ...] = PAPER_MODELS,
    speed_ratio: float = 1.0,
    force: float | None = None,
    damping: float = 0.0,
    harmonics: int = 5,
    freq_range: tuple[float, float] | None = None,
    max_amplitude: float = 0.5,
    backbone_points: int = 60,
    beam: Blade = TABLE2,
) -> PaperFigure:
    """Compute the curves of Fig. 12 + ``mode`` (forced response and backbones).

    Parameters
    ----------
    mode : int
        Cantilever mode (1, 2, 3 for Figs. 13, 14, 15).
    models : tuple of str
        Axial-shortening models to include.
    speed_ratio : float
        Hub speed over omega_n of the mode (the paper: 1).
    force : float, optional
        ``F`` of eq. (40); default ``0.01 k1`` of PM at this speed.
    damping : float
        Viscous damping ratio (the paper: 0).
    harmonics : int
        HB harmonics for the forced response and the backbone.
    freq_range : (float, float), optional
        Frequency-ratio window (over omega_n); default see the module notes.
    max_amplitude : float
        Branches and backbones stop at this amplitude (tip deflection / l).
    backbone_points : int
        Amplitudes on each backbone.
    beam : Blade
        Beam-hub data (default the paper's Table 2).

    Returns
    -------
    PaperFigure
        Forced response and backbone of every model; failures are statuses.
    """
    eqs = {m: constant_speed_equation(m, mode, speed_ratio, beam) for m in models}
    if force is None:
        force = 0.01 * constant_speed_equation("PM", mode, speed_ratio, beam).k1
    if freq_range is None:
        roots = [np.sqrt(e.k1) for e in eqs.values() if e.k1 > 0]
        freq_range = (0.6 * min(roots), 1.6 * max(roots)) if roots else (0.5, 2.5)
    opts = replace(ContinuationOptions(), max_amplitude=max_amplitude)
    curves = {
        m: frequency_response(
            e,
            force=force,
            damping=damping,
            harmonics=harmonics,
            freq_range=freq_range,
            options=opts,
        )
        for m, e in eqs.items()
    }
    amps = np.linspace(0.0, max_amplitude, backbone_points)
    backbones = {m: backbone_hb(e, amps, harmonics=harmonics) for m, e in eqs.items()}
    return PaperFigure(
        int(mode),
        float(speed_ratio),
        float(force),
        float(damping),
        (float(freq_range[0]), float(freq_range[1])),
        curves,
        backbones,
    )
