"""What ``rotbeam paper`` computes: one frozen description of every grid and option.

:class:`PaperConfig` is the single source of truth for the study's defaults (the
full run); :meth:`PaperConfig.preset` gives the coarse ``--quick`` variant. Its
:meth:`~PaperConfig.as_dict` and :meth:`~PaperConfig.digest` are stamped into
``summary.json`` together with the rotbeam version, so an output folder always
says exactly what produced it.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import asdict, dataclass, replace

from ...blade.beam import TABLE2
from ...blade.description import Blade

__all__ = ["PaperConfig"]


@dataclass(frozen=True, kw_only=True)
class PaperConfig:
    """Grids and options of the paper reproduction (defaults: the full run).

    Parameters
    ----------
    beam : Blade
        Beam and hub (default: the paper's Table 2).
    modes : tuple of int
        Cantilever modes studied one at a time (the paper: 1, 2, 3).
    models : tuple of str
        Variants of Table 1 in the speed studies (Figs. 3-9).
    nonlinear_models : tuple of str
        Variants in the amplitude studies (Figs. 10-15); CM is linear.
    speed_ratio : float
        Held hub speed ``Omega`` of Figs. 10-15 (the paper: 1).
    cascade_speeds : tuple of float
        Preset speed ratios of the spin-up simulations (Figs. 3-6, amplitudes of 7-9).
    cascade_periods : float
        Simulated time of each spin-up, pulse included, in nonrotating periods of the
        lowest mode studied (:meth:`cascade_duration`): the runs scale with the beam,
        so a long, slow beam gets the same number of cycles to analyse as Table 2's
        (for which 26 periods are 0.997 s). The torque pulse lasts 2 periods of the
        mode spun up, so at least 3 periods are needed.
    speed_grid : int
        Points of the frequency-versus-speed curves on ``[0, max(cascade_speeds)]``.
    amplitude_max : float
        Largest tip amplitude ``A`` (tip deflection / l) of the backbones.
    amplitude_points : int
        Points per backbone.
    approximations : tuple of str
        Approximate methods compared with the exact period integral.
    response_harmonics : int
        Highest harmonic of the harmonic balance (Figs. 13-15).
    response_damping : float
        Damping ratio in eq. (40) (the paper's equation is undamped: 0). Force and
        frequency window are those of :func:`rotbeam.studies.paper.forced_figures.paper_figure`.
    netcdf : bool
        Also write the rich NetCDF data (Floquet multipliers, Fourier coefficients,
        spectra); the CSV files are always written.
    dpi : int
        Resolution of the PNG figures (the SVGs are resolution-free).
    workers : int
        Processes that render figures while the study computes (1: render inline).
    quick : bool
        Marks the coarse preset.
    """

    beam: Blade = TABLE2
    modes: tuple[int, ...] = (1, 2, 3)
    models: tuple[str, ...] = ("CM", "PM", "KM", "KPM")
    nonlinear_models: tuple[str, ...] = ("PM", "KM", "KPM")
    speed_ratio: float = 1.0
    cascade_speeds: tuple[float, ...] = tuple(round(0.1 * i, 10) for i in range(1, 21))
    cascade_periods: float = 26.0
    speed_grid: int = 81
    amplitude_max: float = 0.3
    amplitude_points: int = 61
    approximations: tuple[str, ...] = ("ttm1", "ttm2", "hb1")
    response_harmonics: int = 5
    response_damping: float = 0.0
    netcdf: bool = True
    dpi: int = 150
    workers: int = 2
    quick: bool = False

    @classmethod
    def preset(cls, *, quick: bool = False, beam: Blade = TABLE2) -> PaperConfig:
        """The full study, or with ``quick`` the coarse one (runs in seconds).

        Parameters
        ----------
        quick : bool
            The coarse preset.
        beam : Blade
            Beam and hub.

        Returns
        -------
        PaperConfig
            The preset.
        """
        full = cls(beam=beam)
        if not quick:
            return full
        return replace(
            full,
            cascade_speeds=(0.375, 0.75, 1.125, 1.5),
            cascade_periods=8.0,
            speed_grid=31,
            amplitude_points=21,
            response_harmonics=3,
            netcdf=False,
            dpi=72,
            quick=True,
        )

    def __post_init__(self) -> None:
        from ..._validate import real

        real("cascade_periods", self.cascade_periods, minimum=3.0, strict=False, maximum=1e4)

    def cascade_duration(self) -> float:
        """Time simulated per spin-up, pulse included.

        Returns
        -------
        float
            ``cascade_periods`` nonrotating periods of mode ``min(modes)`` (s).
        """
        from ...coefficients.betas import mode_coefficients

        omega_n = mode_coefficients(min(self.modes), self.beam).omega_n
        return self.cascade_periods * 2.0 * math.pi / omega_n

    def as_dict(self) -> dict:
        """JSON-ready inputs (the beam as its parameters).

        Returns
        -------
        dict
            Field name -> value.
        """
        d = asdict(self)
        d["beam"] = self.beam.beam_record()
        return d

    def digest(self, version: str) -> str:
        """SHA-256 of the inputs and the rotbeam version (stamped in summary.json).

        Parameters
        ----------
        version : str
            rotbeam's version.

        Returns
        -------
        str
            Hex digest.
        """
        text = json.dumps({"inputs": self.as_dict(), "version": version}, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()
