r"""Adjudication: the frequency error of every reduced model against the Exudyn reference.

For each mode, hub speed ratio and tip amplitude the geometrically exact beam
(:func:`rotbeam.reference.reference_frequency`, held hub speed) is compared with
CM, PM, KM and KPM, each both as the paper's single-mode model (basis
``{phi_mode}``, eq. 38) and as an N-mode model (:mod:`rotbeam.models.nmode`), all
started from rest with the same tip deflection. The single-mode models are
eq. (38) exactly, so their frequency is the energy integral
(:func:`rotbeam.frequency.period_integral_frequency`, ``A = max|q|`` = initial tip
deflection / l); the N-mode models (default N = 6) are integrated (Numba RHS,
DOP853) and timed by the same harmonic fit as the reference. Reported per point:
``error = f_model / f_reference - 1``
and the amplitude-dependence error, ``(f_model(A)/f_model(0)) - (f_ref(A)/f_ref(0))``,
which isolates the nonlinear terms from the linear discretisation error.

Tip amplitudes are given as the *maximum slope* ``A max|phi'|`` in the mode:
a tip deflection of 0.2 l in mode 3 means slopes of 1.57, which no beam can
have (``|v'| <= 1``), so mode 2 and 3 amplitudes are scaled to the slopes of
mode 1 at 0.01, 0.1 and 0.2 (``amplitude_for_slope``): the issue's range
0-0.2 applies literally to mode 1 only. Points run in parallel processes.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..blade.beam import TABLE2
from ..blade.description import Blade
from ..models.variants import VARIANTS
from ..modes.cantilever import cantilever_mode
from . import ReferenceOptions

__all__ = [
    "AdjudicationOptions",
    "Adjudication",
    "adjudicate",
    "amplitude_for_slope",
    "MODE1_SLOPE",
]

log = logging.getLogger(__name__)

MODE1_SLOPE = 1.3765  # max |phi_1'| of the tip-normalised first cantilever mode


def amplitude_for_slope(mode: int, slope: float) -> float:
    """Tip deflection / l whose cantilever shape has maximum slope ``slope``.

    Parameters
    ----------
    mode : int
        Cantilever mode index.
    slope : float
        Largest ``|v'|`` along the beam (-).

    Returns
    -------
    float
        The tip amplitude ``A`` (tip deflection / l).
    """
    z = np.linspace(0.0, 1.0, 4001)
    return float(slope / np.abs(cantilever_mode(mode)(z, 1)).max())


@dataclass(frozen=True, kw_only=True)
class AdjudicationOptions:
    """Grid and discretisation of the adjudication (one source of defaults).

    Parameters
    ----------
    modes : tuple of int
        Cantilever modes compared.
    speed_ratios : tuple of float
        Held hub speeds ``Omega = theta_dot / omega_n`` (-).
    amplitudes : tuple of float
        Mode-1 tip amplitudes / l; modes 2 and 3 use the tip amplitude with the same
        maximum slope (module docstring).
    n_modes : int
        N of the N-mode models.
    models : tuple of str
        Variant names.
    elements, steps_per_period : int
        Discretisation of the reference (:class:`rotbeam.reference.ReferenceOptions`).
    workers : int
        Parallel processes, one grid point each.
    """

    modes: tuple[int, ...] = (1, 2, 3)
    speed_ratios: tuple[float, ...] = (0.0, 1.0, 2.0)
    amplitudes: tuple[float, ...] = (0.01, 0.1, 0.2)
    n_modes: int = 6
    models: tuple[str, ...] = tuple(VARIANTS)
    elements: int = ReferenceOptions.elements
    steps_per_period: int = ReferenceOptions.steps_per_period
    workers: int = 2

    def grid(self) -> list[tuple[int, float, float, float]]:
        """The grid points of the comparison.

        Returns
        -------
        list of tuple
            ``(mode, speed_ratio, mode-1 amplitude, tip amplitude of this mode)``.
        """
        return [
            (m, float(s), a, a if m == 1 else amplitude_for_slope(m, a * MODE1_SLOPE))
            for m in self.modes
            for s in self.speed_ratios
            for a in self.amplitudes
        ]


_POINT_COLUMNS = (
    "mode",
    "speed_ratio",
    "mode1_amplitude",
    "tip_amplitude",
    "max_slope",
    "reference",
    "reference_status",
    "reference_mixing",
    "axial_ratio",
    "continuum_linear",
)
"""Per-point columns of :meth:`Adjudication.table`, before the per-model ones."""


@dataclass(frozen=True)
class Adjudication:
    """The result of :func:`adjudicate`.

    Parameters
    ----------
    rows : list of dict
        One record per grid point (:meth:`table` lists the columns).
    options : AdjudicationOptions
        The grid and discretisation.
    wall_time : float
        Seconds.
    """

    rows: list[dict] = field(default_factory=list)
    options: AdjudicationOptions = AdjudicationOptions()
    wall_time: float = 0.0

    def table(self) -> tuple[list[str], list[list]]:
        """CSV header and rows; ``<model>_<n>_error = f_model / f_reference - 1``.

        Empty cells (NaN) mean the model has no value: ``statically_unstable`` (CM beyond its
        false critical speed) or a failed reference.

        Returns
        -------
        header : list of str
            Column names.
        rows : list of list
            One row per grid point.
        """
        n = self.options.n_modes
        head = list(_POINT_COLUMNS)
        for m in self.options.models:
            head += [f"{m}_1", f"{m}_1_error", f"{m}_{n}", f"{m}_{n}_error"]
        out = []
        for r in self.rows:
            line = [r[k] for k in _POINT_COLUMNS]
            for m in self.options.models:
                for key in (f"{m}_1", f"{m}_N"):
                    f = r[key]
                    ok = math.isfinite(f) and math.isfinite(r["reference"])
                    line += [f, f / r["reference"] - 1.0 if ok else float("nan")]
            out.append(line)
        return head, out


def _point(args) -> dict:
    """Reference and every reduced model at one grid point (runs in a worker)."""
    # the heavy parts (Numba N-mode models, SciPy's integrators) load in the worker
    from ..modes.continuum import continuum_inplane_frequency_ratios
    from . import reference_frequency
    from .free_vibration import multimode_free_vibration, single_mode_free_vibration

    (mode, speed, a1, amp), options, beam = args
    start = time.perf_counter()
    ref = reference_frequency(
        mode,
        speed,
        amp,
        beam=beam,
        options=ReferenceOptions(  # the engine of the shipped tables, which this reproduces
            elements=options.elements, steps_per_period=options.steps_per_period, engine="exudyn"
        ),
    )
    r2 = continuum_inplane_frequency_ratios(mode, [speed], beam)[0, mode - 1]
    z = np.linspace(0.0, 1.0, 4001)
    row = {
        "mode": mode,
        "speed_ratio": speed,
        "mode1_amplitude": a1,
        "tip_amplitude": amp,
        "max_slope": float(amp * np.abs(cantilever_mode(mode)(z, 1)).max()),
        "reference": ref.frequency_ratio if ref.success else float("nan"),
        "reference_status": ref.status,
        "reference_mixing": ref.mixing,
        "reference_message": ref.message,
        "axial_ratio": ref.axial_stiffness_ratio,
        "reference_measured_amplitude": ref.tip_amplitude,
        "continuum_linear": math.sqrt(r2) if r2 > 0 else float("nan"),
    }
    for name in options.models:
        one = single_mode_free_vibration(
            name, mode=mode, speed_ratio=speed, amplitude=amp, beam=beam
        )
        many = multimode_free_vibration(
            name, options.n_modes, mode=mode, speed_ratio=speed, amplitude=amp, beam=beam
        )
        row[f"{name}_1"] = one.frequency_ratio
        row[f"{name}_N"] = many.frequency_ratio
        row[f"{name}_N_status"] = many.status
    row["wall_time"] = time.perf_counter() - start
    log.info(
        "adjudicate mode %d Omega %g A %.4g: ref %.6g (%s, %.1f s)",
        mode,
        speed,
        amp,
        row["reference"],
        ref.status,
        row["wall_time"],
    )
    return row


def adjudicate(
    options: AdjudicationOptions = AdjudicationOptions(), *, beam: Blade = TABLE2
) -> Adjudication:
    """Run the whole comparison, grid points in ``options.workers`` processes.

    Parameters
    ----------
    options : AdjudicationOptions
        Grid and discretisation.
    beam : Blade
        Beam and hub; default the paper's Table 2.

    Returns
    -------
    Adjudication
        Reference and model frequencies and errors per grid point.
    """
    return run_grid(_point, options, beam)


def run_grid(
    point: Callable[[tuple[Any, AdjudicationOptions, Blade]], dict],
    options: AdjudicationOptions,
    beam: Blade,
) -> Adjudication:
    """``point`` (a module-level function, so it pickles) at every grid point, in
    ``options.workers`` processes; the one grid runner of both adjudications."""
    start = time.perf_counter()
    jobs = [(g, options, beam) for g in options.grid()]
    if options.workers > 1 and len(jobs) > 1:
        # longest (mode 1: stiffest N-mode integrations) first for load balance
        with ProcessPoolExecutor(max_workers=options.workers) as pool:
            rows = list(pool.map(point, jobs))
    else:
        rows = [point(j) for j in jobs]
    return Adjudication(rows, options, time.perf_counter() - start)
