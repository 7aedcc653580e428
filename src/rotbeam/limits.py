"""The documented range of every physical input, and why (one source for library, CLI, docs).

A value outside its range is an :class:`~rotbeam.errors.InputError` naming the key
and the range, never an overflow deep inside an analysis. The ranges are wide --
from a millimetre cantilever to a kilometre tether, from a small robot arm's hub to
a multi-megawatt rotor -- and are chosen so that every derived quantity
(``beta^2 = EI / (rho l^4)``, ``m_b l^2``, ``omega_n``) stays many decades inside
double precision, whatever the combination.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "BEAM_RANGES",
    "BLADE_RANGES",
    "EXCITATION_RANGE",
    "MAX_MODE",
    "MAX_SPEED_RATIO",
    "REFERENCE_TIP_FRACTION",
    "Range",
]


@dataclass(frozen=True)
class Range:
    """A closed interval ``[low, high]`` of one input, with its unit and its reason.

    Parameters
    ----------
    low, high : float
        The bounds, in ``unit``.
    unit : str
        The unit as the docs print it (``"1"`` for a dimensionless ratio).
    why : str
        Why the bounds are where they are (quoted in the docs).
    """

    low: float
    high: float
    unit: str
    why: str

    def text(self) -> str:
        """How error messages and docs quote the range.

        Returns
        -------
        str
            E.g. ``"[0.001, 1000] m"``.
        """
        unit = f" {self.unit}" if self.unit and self.unit != "1" else ""
        return f"[{self.low:g}, {self.high:g}]{unit}"


BEAM_RANGES: dict[str, Range] = {
    "length": Range(
        1e-3,
        1e3,
        "m",
        "a 1 mm cantilever to a 1 km tether; blades and arms lie well inside",
    ),
    "flexural_rigidity": Range(
        1e-12,
        1e15,
        "N m^2",
        "a micrometre strip (~1e-9) to 100 times the stiffest blade root (IEA 15 MW: "
        "~1e11 in bending, 1.5e13 in torsion); a stiffer structure is not a flexible beam",
    ),
    "mass_per_length": Range(
        1e-9,
        1e5,
        "kg/m",
        "a microfabricated strip (~1e-6) to a blade root or steel tower (~1e4)",
    ),
    "axial_stiffness": Range(
        1e-3, 1e17, "N", "EA of a micrometre strip (~1e2) to 1e6 times a blade root's"
    ),
    "hub_radius": Range(0.0, 1e3, "m", "0 (clamp on the axis) to the longest beam"),
    "hub_mass": Range(0.0, 1e7, "kg", "0 to ten times a multi-megawatt rotor's hub and nacelle"),
    "hub_inertia": Range(
        0.0, 1e10, "kg m^2", "0 to ten times the largest wind-turbine rotor (~3.5e8)"
    ),
}
"""Range of each beam-file value, by the name of its :meth:`~rotbeam.blade.Blade.uniform`
argument."""

_ANGLE = Range(-360.0, 360.0, "deg", "one turn either way")
_TIP_INERTIA = Range(
    0.0, 1e11, "kg m^2", "up to ten times a 22 MW rotor and nacelle about the tower top"
)
_OFFSET = Range(-1e3, 1e3, "m", "within a beam length of the axis, either side")
_PRODUCT = Range(-1e11, 1e11, "kg m^2", "within the largest moment of inertia, either sign")
_SECTION = Range(-1e2, 1e2, "m", "within the widest chord or tower diameter (~10 m) tenfold")
BLADE_RANGES: dict[str, Range] = {
    "length": BEAM_RANGES["length"],
    "hub_radius": BEAM_RANGES["hub_radius"],
    "mass_per_length": BEAM_RANGES["mass_per_length"],
    "flap_stiffness": BEAM_RANGES["flexural_rigidity"],
    "edge_stiffness": BEAM_RANGES["flexural_rigidity"],
    "torsion_stiffness": BEAM_RANGES["flexural_rigidity"],
    "flap_inertia": Range(0.0, 1e6, "kg m", "section mass moment of inertia per length"),
    "edge_inertia": Range(0.0, 1e6, "kg m", "section mass moment of inertia per length"),
    "twist": _ANGLE,
    "inertia_twist": _ANGLE,
    "pitch": _ANGLE,
    "tip_mass": Range(
        0.0, 1e7, "kg", "up to ten times a 22 MW rotor and nacelle on a tower top (~1e6)"
    ),
    "tip_flap_inertia": _TIP_INERTIA,
    "tip_edge_inertia": _TIP_INERTIA,
    "rotor_speed": Range(0.0, 1e6, "rpm", "beyond the fastest ultracentrifuge (~1.5e5 rpm)"),
    "hub_mass": BEAM_RANGES["hub_mass"],
    "hub_inertia": BEAM_RANGES["hub_inertia"],
    "axial_stiffness": Range(
        1e-3,
        1e20,
        "N",
        "EA of a micrometre strip (~1e2) up to the 1e16-5e17 N that BModes decks write as "
        "a stand-in for an inextensible beam (a stiffer value only rounds the axial modes "
        "away)",
    ),
    "tip_torsion_inertia": _TIP_INERTIA,
    "tip_offset": _OFFSET,
    "tip_axial_offset": _OFFSET,
    "tip_flap_edge_product": _PRODUCT,
    "tip_torsion_edge_product": _PRODUCT,
    "tip_flap_torsion_product": _PRODUCT,
    "mass_centre_offset": _SECTION,
    "shear_centre_offset": _SECTION,
    "tension_centre_offset": _SECTION,
    "wire_stiffness": Range(0.0, 1e13, "N/m", "0 to a hundred times a stiff steel guy wire"),
}
"""Range of each :class:`~rotbeam.blade.Blade` field: the beam's, where they share one."""

MAX_SPEED_RATIO = 20.0
"""Largest hub speed ratio ``Omega = theta_dot / omega_n``.

Blades and arms run at ``Omega`` below about 3 for their first mode (wind turbines
0.2-0.5, helicopter flap modes ~1-3). At ``Omega = 20`` the centrifugal stiffening
already dominates bending by a factor ~400, the stiffened models vibrate tens of
times faster than ``omega_n`` (so a time integration needs that many more steps)
and the softening ones are deep in static divergence; beyond it no model here says
anything physical, and ``Omega^2`` terms reach overflow long before ``1e308``.
"""

MAX_MODE = 50
"""Highest cantilever mode index any analysis accepts.

Measured (``nodes`` versus ``3 nodes``, and the exact identities ``beta_2 = 1/4``,
``beta_5 = k^4/4``): up to mode 50 every beta is converged to 1e-12 relative except
``beta_3`` and ``beta_12``, which lose digits to cancellation as ``k^2`` times
round-off (2e-9 at mode 50); one mode costs a 451-node rule, i.e. milliseconds; the
Rayleigh quotients of the shapes equal ``k^4`` to 1e-10. Physically, shear and
rotary inertia (absent from the Euler-Bernoulli model) shift mode ``i``'s frequency
by about ``2 (k_i r / l)^2``: at mode 50 (``k = 155.5``) that stays below 1 % only
for slenderness ``l / r`` above ~2000, so higher modes describe no real beam.
The cost of a mode grows as its node count squared (the nested integrals of
eq. 30), so the cap also bounds the cost and memory of one mode.
"""

MAX_REFERENCE_MODE = 20
"""Highest mode the geometrically exact reference releases.

Its ANCF cable needs several elements per half-wave for a clean single line; at the
default 16 elements mode 20 already has fewer than two, and a release from a
higher cantilever shape rings in many beam modes at once (status ``mixed``).
"""


REFERENCE_TIP_FRACTION = 0.3
"""Largest initial tip deflection of the blade reference, as a fraction of the blade
length ``L``.

The release shape is the linear mode scaled to that tip deflection: at 0.3 L the first
flap mode's root slopes reach about 0.45 and the second mode's about 1, where a linear
mode shape is no longer a shape the blade vibrates in (the record mixes many modes),
and no shortening model is meant for such deflections (their expansions are to fourth
order in the slopes).
"""


EXCITATION_RANGE = Range(
    1e-2,
    1e2,
    "",
    "excitation frequency w / omega_n: below 1/100 the response is quasi-static and one "
    "forcing period spans a hundred free periods, which the fixed-step Floquet "
    "integration no longer resolves; above 100 the response is mass-dominated "
    "(amplitude ~ F / w^2) and no resonance of the model lies there",
)
"""Range of forced-response excitation frequencies ``w / omega_n`` (eq. 40)."""
