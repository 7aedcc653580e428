r"""The rod's section description: the one place stiffness, inertia and frames enter.

At every station the section is described in its principal frame by

* a *stiffness* matrix over the strains ``(axial, torsion, flapwise curvature, edgewise
  curvature)`` (:mod:`.kernels`): the shear-rigid (Kirchhoff) restriction of the usual
  6 x 6 section stiffness ``(axial, shear, shear, torsion, flap, edge)``. Without offsets
  it is ``diag(EA, GJ, EI_flap, EI_edge)``; a tension-centre offset fills the
  axial-bending entries and a shear-centre offset the torsion-bending ones, so the
  coupled sections enter here without touching the element;
* a *mass* per length and the section's mass moments of inertia (flapwise, edgewise),
  about axes turned by their own angle (``inertia_twist``);
* the angle of the principal axes, ``theta = twist + pitch`` (deg in the blade
  description), with the convention of the blade's finite-element modes: the flapwise
  director is ``cos(theta) E_w + sin(theta) E_v``.

Properties vary linearly between stations, as in the blade description; the rod's mesh
puts a node on every station, so each element sees linear properties and the element's
Gauss points read them exactly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ... import _validate as v
from ...blade.description import Blade
from ...errors import InputError

__all__ = ["RodSections", "rod_sections", "TORSION_STAND_IN"]

TORSION_STAND_IN = 100.0
"""``GJ / max(EI_flap, EI_edge)`` at a station of a blade that gives no torsional
stiffness: the stand-in the BModes decks themselves use for "torsionally stiff"."""


@dataclass(frozen=True, eq=False)
class RodSections:
    """Stations of the rod: what the element integrates (module docstring).

    Parameters
    ----------
    span : ndarray
        Stations ``r/L`` (-), 0 to 1.
    length : float
        Blade length ``L`` (m).
    hub_radius : float
        Root radius along the blade axis (m).
    precone : float
        Precone ``beta`` (rad).
    mass_per_length : ndarray
        ``m`` (kg/m) per station.
    stiffness : ndarray
        ``(station, 4, 4)`` section stiffness over (axial, torsion, flap, edge) strains
        (N, N m^2 and N m units as the strains require).
    angle : ndarray
        Principal-axis angle ``theta`` (rad) per station, pitch included.
    flap_inertia, edge_inertia : ndarray
        Section mass moments of inertia per length (kg m).
    inertia_angle : ndarray
        Angle of the inertia axes (rad), pitch included.
    tip_mass : float
        Point mass at the tip (kg).
    tip_flap_inertia, tip_edge_inertia : float
        Rotary inertia of the tip mass (kg m^2) about the tip section's axes.
    """

    span: np.ndarray
    length: float
    hub_radius: float
    precone: float
    mass_per_length: np.ndarray
    stiffness: np.ndarray
    angle: np.ndarray
    flap_inertia: np.ndarray
    edge_inertia: np.ndarray
    inertia_angle: np.ndarray
    tip_mass: float = 0.0
    tip_flap_inertia: float = 0.0
    tip_edge_inertia: float = 0.0

    def at(self, zeta: np.ndarray, name: str) -> np.ndarray:
        """A station field between stations (linear in ``r/L``).

        Parameters
        ----------
        zeta : ndarray
            Span fractions ``r/L`` (-).
        name : str
            Field name (``"stiffness"`` gives ``(..., 4, 4)``).

        Returns
        -------
        ndarray
            The field at ``zeta``, in its units.
        """
        values = getattr(self, name)
        z = np.asarray(zeta, dtype=float)
        if values.ndim == 1:
            return np.interp(z, self.span, values)
        flat = values.reshape(values.shape[0], -1)
        out = np.stack([np.interp(z, self.span, flat[:, k]) for k in range(flat.shape[1])], -1)
        return out.reshape(z.shape + values.shape[1:])


def rod_sections(
    blade: Blade, *, axial_stiffness: float, torsion_stiffness: np.ndarray | None = None
) -> RodSections:
    """The sections of ``blade`` as the rod reads them.

    Parameters
    ----------
    blade : Blade
        The description (stations, hub, precone, pitch, tip mass, section inertias).
    axial_stiffness : float
        ``EA`` (N), > 0, the same at every station: blade decks give stand-ins such as
        1e16 N for "inextensible", which no time integration carries; the reference
        chooses a finite value and shows the results do not depend on it.
    torsion_stiffness : ndarray, optional
        ``GJ`` (N m^2) per station; default the blade's, else :data:`TORSION_STAND_IN`
        times the larger bending stiffness.

    Returns
    -------
    RodSections
        Stiffness ``diag(EA, GJ, EI_flap, EI_edge)`` per station (no offsets yet: the
        blade description carries none), masses, inertias and angles.
    """
    ea = v.real("axial_stiffness", axial_stiffness, minimum=0.0)
    if torsion_stiffness is None:
        if blade.torsion_stiffness is not None:
            torsion_stiffness = np.asarray(blade.torsion_stiffness, dtype=float)
        else:
            bend = np.maximum(blade.flap_stiffness, blade.edge_stiffness)
            torsion_stiffness = TORSION_STAND_IN * bend
    gj = np.asarray(torsion_stiffness, dtype=float)
    if gj.shape != blade.span.shape or not np.all(gj > 0.0):
        raise InputError("torsion_stiffness: one positive value (N m^2) per station")
    n = blade.span.size
    stiff = np.zeros((n, 4, 4))
    stiff[:, 0, 0] = ea
    stiff[:, 1, 1] = gj
    stiff[:, 2, 2] = blade.flap_stiffness
    stiff[:, 3, 3] = blade.edge_stiffness
    jf, je, jtw = blade.section_inertias()
    pitch = float(blade.pitch)
    return RodSections(
        span=np.asarray(blade.span, dtype=float),
        length=float(blade.length),
        hub_radius=float(blade.hub_radius),
        precone=float(np.radians(blade.precone)),
        mass_per_length=np.asarray(blade.mass_per_length, dtype=float),
        stiffness=stiff,
        angle=np.radians(np.asarray(blade.twist, dtype=float) + pitch),
        flap_inertia=np.asarray(jf, dtype=float),
        edge_inertia=np.asarray(je, dtype=float),
        inertia_angle=np.radians(np.asarray(jtw, dtype=float) + pitch),
        tip_mass=float(blade.tip_mass),
        tip_flap_inertia=float(blade.tip_flap_inertia),
        tip_edge_inertia=float(blade.tip_edge_inertia),
    )
