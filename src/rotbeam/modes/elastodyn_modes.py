r"""ElastoDyn's blade and tower mode shapes: picked by content, fitted, checked.

ElastoDyn (OpenFAST) holds three blade shapes (``BldFl1Sh``, ``BldFl2Sh``,
``BldEdgSh``) and four tower shapes (``TwFAM1Sh``, ``TwFAM2Sh``, ``TwSSM1Sh``,
``TwSSM2Sh``), each an ``x^2..x^6`` polynomial with unit tip deflection
(:mod:`.polynomial`). :func:`elastodyn_shapes` computes them from a description:

1. **The modes**, by finite elements at the rotor speed, of the blade as ElastoDyn's
   authors recommend computing them (:func:`elastodyn_practice`: flap and edge
   uncoupled), or of the blade as given (``practice="as_given"``).
2. **The pick, by content, never by order.** The pure shapes are the modes of the
   uncoupled blade; each pure family is ordered by its nodes. Each ElastoDyn name gets
   the mode whose principal-axis displacement has the largest mass-weighted MAC with
   its pure shape (one mode per name, largest total MAC). The pure modes are
   mass-orthogonal, so these MACs are the mode's energy shares in them: below
   :data:`COUPLED_MAC` the pick is a warning (coupled), below :data:`MIN_MAC` the
   mode is not found. The name's component (the "prominent component") is kept, the
   other dropped.
3. **The fit** of that component (tip-normalised) on a dense span sampling:
   least squares with the coefficients summing to 1, or the Rayleigh-Ritz polynomial
   of ElastoDyn's own sums.
4. **The check**: ElastoDyn's frequency of the polynomial (its ``Coeff`` sums,
   :class:`~.polynomial.CoeffSums`) over the same sums of the finite-element shape
   itself. Both omit what ElastoDyn's sums omit (in-plane softening, precone), so
   the ratio is the shift the fit alone causes; beyond ``tolerance`` (1 %) it is a
   warning.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from .. import _validate as v
from ..blade.description import Blade, IgnoredInput
from ..errors import InputError
from ..status import FAILED, MODE_NOT_FOUND, OK, STATICALLY_UNSTABLE
from .fem import Discretisation
from .mac import mac_matrix
from .polynomial import (
    GRAVITY,
    TARGETS,
    CoeffSums,
    Kind,
    ShapePolynomial,
    Target,
    fit_polynomial,
)
from .rotating import BladeModes, BladeSolver

__all__ = [
    "ElastoDynOptions",
    "ElastoDynShapes",
    "FittedMode",
    "elastodyn_practice",
    "elastodyn_shapes",
]

MIN_MAC = 0.25
"""Smallest MAC with its pure shape a picked mode may have. The pure modes are
mass-orthogonal, so a mode's MACs with them are the shares of its kinetic energy in
each: below a quarter, the mode is not that one (it lies above the computed modes)."""
COUPLED_MAC = 0.5
"""Below this MAC a picked mode is more other modes than its pure shape (a veering
pair shares about half each): a warning, since ElastoDyn's shapes are uncoupled."""
PURE_SHARE = 0.999
"""Energy share the uncoupled blade's reference modes must reach (untwisted and
unpitched, bending alone decouples exactly; a coupling added to the model and not
dropped by :func:`elastodyn_practice` would show here)."""


@dataclass(frozen=True)
class ElastoDynOptions:
    """How :func:`elastodyn_shapes` computes, fits and checks the shapes.

    Parameters
    ----------
    practice : str
        ``"elastodyn"``: the modes of the blade as ElastoDyn's authors recommend
        (:func:`elastodyn_practice`); ``"as_given"``: the blade as described (twist,
        pitch, rotary inertia), each mode's dominant principal-axis component fitted.
    fit : str
        ``"least_squares"``: the polynomial closest to the finite-element shape (the
        authors' practice); ``"ritz"``: the polynomial whose ElastoDyn frequency is
        stationary (Rayleigh-Ritz on the ``Coeff`` sums), matched to the mode by MAC.
    nodes : int or None
        ElastoDyn's ``BldNodes``/``TwrNodes`` for the frequency sums; ``None``: the
        caller's file gives none, use :data:`DEFAULT_NODES`.
    samples : int
        Evenly spaced span samples of the fit, >= 11.
    tolerance : float
        Largest shift of ElastoDyn's frequency by the fit before a warning (-).
    n_modes : int
        Finite-element modes searched for the targets.
    gravity : float
        ``g`` (m/s^2) of ElastoDyn's tower frequency.
    discretisation : Discretisation
        Finite-element mesh.
    """

    practice: Literal["elastodyn", "as_given"] = "elastodyn"
    fit: Literal["least_squares", "ritz"] = "least_squares"
    nodes: int | None = None
    samples: int = 401
    tolerance: float = 0.01
    n_modes: int = 12
    gravity: float = GRAVITY
    discretisation: Discretisation = field(default_factory=Discretisation)

    def __post_init__(self) -> None:
        if self.practice not in ("elastodyn", "as_given"):
            raise InputError(f"practice: must be 'elastodyn' or 'as_given', got {self.practice!r}")
        if self.fit not in ("least_squares", "ritz"):
            raise InputError(f"fit: must be 'least_squares' or 'ritz', got {self.fit!r}")
        if self.nodes is not None:
            object.__setattr__(self, "nodes", v.integer("nodes", self.nodes, maximum=10_000))
        object.__setattr__(
            self, "samples", v.integer("samples", self.samples, minimum=11, maximum=100_000)
        )
        tol = v.real("tolerance", self.tolerance, minimum=0.0, maximum=1.0)
        object.__setattr__(self, "tolerance", tol)
        object.__setattr__(self, "n_modes", v.integer("modes", self.n_modes, maximum=200))
        g = v.real("gravity", self.gravity, minimum=0.0, strict=False, maximum=100.0)
        object.__setattr__(self, "gravity", g)


@dataclass(frozen=True)
class FittedMode:
    """One ElastoDyn shape: the finite-element mode it holds, its fit and its check.

    Parameters
    ----------
    target : Target
        Name, family and ordinal.
    mode : int
        Index of the finite-element mode (ascending frequency, 0-based).
    frequency_hz : float
        The finite-element frequency (Hz).
    share : float
        Kinetic-energy share of the mode in the target's family (-).
    reference_mac : float
        Mass-weighted MAC against the pure shape (-); 1 under the recommended practice.
    polynomial : ShapePolynomial
        The coefficients written to the file.
    fit_rms : float
        RMS of polynomial minus tip-normalised component over the samples (-).
    rayleigh_frequency_hz : float
        ElastoDyn's frequency of the polynomial (:class:`CoeffSums`, Hz).
    shape_rayleigh_frequency_hz : float
        The same sums over the finite-element shape itself (Hz).
    tuner : float
        The modal stiffness tuner in both (-).
    """

    target: Target
    mode: int
    frequency_hz: float
    share: float
    reference_mac: float
    polynomial: ShapePolynomial
    fit_rms: float
    rayleigh_frequency_hz: float
    shape_rayleigh_frequency_hz: float
    tuner: float = 1.0

    @property
    def shift(self) -> float:
        """How much the fit moves ElastoDyn's frequency (-): polynomial over shape - 1.

        Infinite when ElastoDyn's sums give the shape no positive stiffness (a tower
        whose top weight buckles it in ElastoDyn's estimate) but the polynomial some.
        """
        if self.shape_rayleigh_frequency_hz == 0.0:
            return 0.0 if self.rayleigh_frequency_hz == 0.0 else math.inf
        return self.rayleigh_frequency_hz / self.shape_rayleigh_frequency_hz - 1.0

    def to_dict(self) -> dict[str, Any]:
        """The JSON record of the mode.

        Returns
        -------
        dict
            ``name``, ``label``, ``frequency_hz``, ``coefficients``, ``fit_rms``,
            ``rayleigh_frequency_hz`` and the check's details.
        """
        return {
            "name": self.target.name,
            "label": self.target.label,
            "frequency_hz": self.frequency_hz,
            "coefficients": self.polynomial.coefficients.tolist(),
            "fit_rms": self.fit_rms,
            "rayleigh_frequency_hz": self.rayleigh_frequency_hz,
            "shape_rayleigh_frequency_hz": self.shape_rayleigh_frequency_hz,
            "rayleigh_shift": self.shift,
            "fe_mode": self.mode + 1,
            "energy_share": self.share,
            "reference_mac": self.reference_mac,
        }


@dataclass(frozen=True, eq=False)
class ElastoDynShapes:
    """The ElastoDyn mode shapes of one blade or tower at one rotor speed.

    Parameters
    ----------
    kind : str
        ``"blade"`` or ``"tower"``.
    rpm : float
        Rotor speed of the modes and of ElastoDyn's frequency sums (rpm).
    nodes : int
        ``BldNodes``/``TwrNodes`` of the sums.
    options : ElastoDynOptions
        What was asked.
    modes : tuple of FittedMode
        One per target, in file order (empty unless ``status`` is ``"ok"``).
    fe : BladeModes
        The finite-element modes the shapes come from.
    dropped : tuple of IgnoredInput
        Inputs left out of the modes (the practice's and the model's).
    warnings : tuple of str
        One line per mode whose fit moves its ElastoDyn frequency by more than
        ``options.tolerance``.
    status, message : str
        ``"ok"``, ``"mode_not_found"``, ``"statically_unstable"`` or ``"failed"``.
    """

    kind: str
    rpm: float
    nodes: int
    options: ElastoDynOptions
    modes: tuple[FittedMode, ...]
    fe: BladeModes
    dropped: tuple[IgnoredInput, ...]
    warnings: tuple[str, ...] = ()
    status: str = OK
    message: str = ""

    def coefficients(self) -> dict[str, list[float]]:
        """ElastoDyn name -> ``[c2, .., c6]``, for the file writers.

        Returns
        -------
        dict
            E.g. ``{"BldFl1Sh": [...], "BldFl2Sh": [...], "BldEdgSh": [...]}``.
        """
        return {m.target.name: m.polynomial.coefficients.tolist() for m in self.modes}

    def to_dict(self) -> dict[str, Any]:
        """The JSON payload of ``rotbeam elastodyn``.

        Returns
        -------
        dict
            ``modes``, ``status``, ``message``, ``warnings`` and how they were made.
        """
        return {
            "blade": self.fe.blade.name,
            "kind": self.kind,
            "rpm": self.rpm,
            "nodes": self.nodes,
            "practice": self.options.practice,
            "fit": self.options.fit,
            "status": self.status,
            "message": self.message,
            "warnings": list(self.warnings),
            "modes": [m.to_dict() for m in self.modes],
            "dropped": [item.to_dict() for item in self.dropped],
        }


def elastodyn_practice(blade: Blade, kind: Kind = "blade") -> tuple[Blade, list[IgnoredInput]]:
    """The blade as ElastoDyn's authors recommend computing its mode shapes.

    ElastoDyn's shapes are uncoupled and follow the principal axes; its generalized
    mass and stiffness (``Coeff``) use the mass, the flap and edge stiffness, the tip
    mass, the hub radius and the rotor speed only. So the modes are computed without
    structural twist or pitch (flap and edge then decouple), without the sections'
    rotary inertia and, for a blade, without the tip mass's rotary inertia (ElastoDyn's
    tip brake is a point mass; a tower keeps its top mass's). Torsion is rigid and
    offsets are absent in rotbeam's bending model already. Kept: mass, stiffness,
    length, hub radius, precone, tip mass, rotor speed.

    Parameters
    ----------
    blade : Blade
        The description.
    kind : str
        ``"blade"`` or ``"tower"``.

    Returns
    -------
    blade : Blade
        The reduced description.
    dropped : list of IgnoredInput
        What was set to zero, with its largest magnitude (nonzero ones only).
    """
    dropped: list[IgnoredInput] = []

    def drop(name: str, value: float, reason: str) -> None:
        if value:
            dropped.append(IgnoredInput(name, float(value), reason))

    drop("twist", np.max(np.abs(blade.twist)), "shapes computed untwisted (uncoupled)")
    drop("pitch", abs(blade.pitch), "shapes computed unpitched (uncoupled)")
    for name in ("flap_inertia", "edge_inertia"):
        values = getattr(blade, name)
        drop(name, 0.0 if values is None else np.max(values), "ElastoDyn has no rotary inertia")
    changes: dict[str, Any] = {
        "twist": np.zeros_like(blade.twist),
        "pitch": 0.0,
        "flap_inertia": None,
        "edge_inertia": None,
        "inertia_twist": None,
    }
    if kind == "blade":
        for name in ("tip_flap_inertia", "tip_edge_inertia"):
            drop(name, getattr(blade, name), "ElastoDyn's tip mass is a point mass")
            changes[name] = 0.0
    return blade.replace(**changes), dropped


def elastodyn_shapes(
    blade: Blade,
    rpm: float | None = None,
    *,
    kind: Kind = "blade",
    options: ElastoDynOptions = ElastoDynOptions(),
    tuners: dict[str, float] | None = None,
) -> ElastoDynShapes:
    """ElastoDyn's blade (or tower) mode shapes: picked, fitted and checked.

    Parameters
    ----------
    blade : Blade
        The description (a tower: flap = fore-aft, edge = side-side).
    rpm : float or None
        Rotor speed (rpm), >= 0; ``None``: the file's (0 if none). A tower: 0.
    kind : str
        ``"blade"`` (BldFl1Sh, BldFl2Sh, BldEdgSh) or ``"tower"`` (TwFAM1Sh, TwFAM2Sh,
        TwSSM1Sh, TwSSM2Sh).
    options : ElastoDynOptions
        Practice, fit, nodes, tolerance, mesh.
    tuners : dict or None
        ElastoDyn's modal stiffness tuners by name (``{"FlStTunr(1)": 1.0}``); 1 if absent.

    Returns
    -------
    ElastoDynShapes
        One fitted polynomial per target with ElastoDyn's frequency of it, warnings
        for fits that move it by more than ``options.tolerance``, and a status.
    """
    if kind not in TARGETS:
        raise InputError(f"kind: must be 'blade' or 'tower', got {kind!r}")
    if rpm is None:
        rpm = blade.rotor_speed or 0.0
    rpm = v.real("rpm", rpm, minimum=0.0, strict=False)
    if kind == "tower" and rpm != 0.0:
        raise InputError(f"rpm: a tower does not rotate, must be 0 rpm, got {rpm:g}")
    pure_blade, dropped = elastodyn_practice(blade, kind)
    dropped += [i for i in blade.ignored if i.nonzero]
    pure = BladeSolver(pure_blade, options.discretisation).modes(rpm, options.n_modes)
    fe = pure
    if options.practice == "as_given":
        fe = BladeSolver(blade, options.discretisation).modes(rpm, options.n_modes)
    sums = CoeffSums.of(pure_blade, rpm, kind=kind, nodes=options.nodes, gravity=options.gravity)
    nodes = int(sums.x.size)

    impure: list[str] = []  # the uncoupled blade's references must be pure shapes

    def result(status: str, message: str, modes: tuple[FittedMode, ...] = ()) -> ElastoDynShapes:
        warnings = impure + [w for m in modes for w in _warnings(m, options.tolerance)]
        return ElastoDynShapes(
            kind, rpm, nodes, options, modes, fe, tuple(dropped), tuple(warnings), status, message
        )

    if fe.status != OK:
        return result(STATICALLY_UNSTABLE, fe.message)
    targets = TARGETS[kind]
    x = np.linspace(0.0, 1.0, options.samples)
    weight = np.sqrt(pure_blade.at(x, "mass_per_length"))  # uniform samples: dx cancels
    refs = _pure_references(pure, targets)
    if isinstance(refs, str):
        return result(MODE_NOT_FOUND, refs)
    for t, k in zip(targets, refs):
        share = float(pure.participation[k, t.component])
        if share < PURE_SHARE:
            impure.append(
                f"{t.name} ({t.label}): the uncoupled blade's mode {k + 1} is only "
                f"{100 * share:.1f} % {t.family}: its reference shape is not pure"
            )
    twisted = blade if fe is not pure else None
    principal = _principal(fe, x, twisted)  # (mode, 2, point)
    ref_shapes = pure.shape(x)[refs]
    table = mac_matrix(  # mass-weighted (the samples are uniform, so dx cancels)
        (ref_shapes * weight).reshape(len(refs), -1), (principal * weight).reshape(fe.n_modes, -1)
    )
    pick = _assign(table)
    macs = table[np.arange(len(refs)), pick]
    fitted = []
    for t, i, mac in zip(targets, pick, macs):
        share = float(fe.participation[i, t.component])
        if mac < MIN_MAC:
            return result(
                MODE_NOT_FOUND,
                f"{t.name}: no mode among the lowest {fe.n_modes} is the pure {t.label} "
                f"shape (the closest, mode {i + 1}, has MAC {mac:.3f}); compute more modes",
            )
        tuner = 1.0 if tuners is None or t.tuner is None else float(tuners.get(t.tuner, 1.0))
        mode = _fit_mode(t, i, fe, x, sums, options, twisted, tuner)
        if isinstance(mode, str):
            return result(FAILED, mode)
        fitted.append(
            FittedMode(
                t, int(i), float(fe.frequencies_hz[i]), share, float(mac), *mode, tuner=tuner
            )
        )
    return result(OK, "", tuple(fitted))


def _assign(table: np.ndarray) -> np.ndarray:
    """Column of each row maximising the total (rows <= columns; exact).

    A row's column in the best assignment is among its ``rows`` best columns (any
    other would leave one of those free to swap in), so at most ``rows ** rows``
    choices are tried: 256 for a tower's four shapes.
    """
    rows = table.shape[0]
    best = np.argsort(-table, axis=1)[:, :rows]
    top, choice = -np.inf, best[:, 0]
    for combo in itertools.product(*best):  # capped: rows ** rows candidates
        if len(set(combo)) == rows:
            total = float(table[np.arange(rows), list(combo)].sum())
            if total > top:
                top, choice = total, np.array(combo)
    return choice


def _principal(
    fe: BladeModes, x: np.ndarray, twisted: Blade | None, derivative: int = 0
) -> np.ndarray:
    """Principal-axis displacement ``(u_f, u_e)`` or its x-derivative, ``(mode, 2, point)``.

    ``u = R(theta) (w, v)`` with ``theta = twist + pitch``, linear between stations, so
    ``u' = R q' + theta' J u`` and ``u'' = R q'' + 2 theta' J R q' - theta'^2 u``, with
    ``J (a, b) = (b, -a)``. ``twisted=None``: untwisted, ``u = (w, v)``.
    """
    if twisted is None:
        return fe.shape(x, derivative)
    theta = np.radians(twisted.at(x, "twist") + twisted.pitch)
    s = twisted.span
    k = np.clip(np.searchsorted(s, x, side="right") - 1, 0, s.size - 2)
    slope = np.radians(np.diff(twisted.twist) / np.diff(s))[k]

    def rotate(q: np.ndarray) -> np.ndarray:
        c, sn = np.cos(theta), np.sin(theta)
        return np.stack([q[:, 0] * c + q[:, 1] * sn, q[:, 1] * c - q[:, 0] * sn], axis=1)

    def turn(u: np.ndarray) -> np.ndarray:  # J u
        return np.stack([u[:, 1], -u[:, 0]], axis=1)

    r = [rotate(fe.shape(x, d)) for d in range(derivative + 1)]
    if derivative == 0:
        return r[0]
    if derivative == 1:
        return r[1] + slope * turn(r[0])
    return r[2] + 2.0 * slope * turn(r[1]) - slope**2 * r[0]


def _pure_references(pure: BladeModes, targets: tuple[Target, ...]) -> list[int] | str:
    """Index of each target's pure mode: its family's modes ascending (by their nodes)."""
    out = []
    for t in targets:
        family = np.flatnonzero(pure.participation[:, t.component] > 0.5)
        if family.size < t.ordinal:
            return (
                f"{t.name}: the lowest {pure.n_modes} modes hold only {family.size} "
                f"{t.family} mode(s); compute more modes"
            )
        out.append(int(family[t.ordinal - 1]))
    return out


def _fit_mode(
    t: Target,
    i: int,
    fe: BladeModes,
    x: np.ndarray,
    sums: CoeffSums,
    options: ElastoDynOptions,
    twisted: Blade | None,
    tuner: float,
) -> tuple[ShapePolynomial, float, float, float] | str:
    """The fit of mode ``i``'s component and ElastoDyn's sums of the fit and of the shape."""
    component = _principal(fe, x, twisted)[i, t.component]
    tip = float(component[-1])
    if not abs(tip) > 1e-6 * float(np.max(np.abs(component))):
        return f"{t.name}: the {t.family} deflection of mode {i + 1} vanishes at the tip"
    y = component / tip
    if options.fit == "ritz":
        _, candidates = sums.ritz(t.component)
        samples = np.array([p(x) for p in candidates])
        poly = candidates[int(np.argmax(mac_matrix(samples, y[None, :])[:, 0]))]
        rms = float(np.sqrt(np.mean((poly(x) - y) ** 2)))
    else:
        poly, rms = fit_polynomial(x, y)
    # the same sums over the fitted component itself: the shift is the fit's alone
    d = [_principal(fe, sums.x, twisted, k)[i, t.component] / tip for k in range(3)]
    shape_f = sums.frequency_hz(t.component, *d, tuner=tuner)
    poly_f = sums.polynomial_frequency_hz(t.component, poly, tuner=tuner)
    return poly, rms, poly_f, shape_f


def _warnings(m: FittedMode, tolerance: float) -> list[str]:
    """A line if the fit moves ElastoDyn's frequency too far; one if the mode is coupled."""
    out = []
    if m.shape_rayleigh_frequency_hz == 0.0 or m.rayleigh_frequency_hz == 0.0:
        which = "shape" if m.shape_rayleigh_frequency_hz == 0.0 else "polynomial"
        out.append(
            f"{m.target.name} ({m.target.label}): ElastoDyn's sums give the {which} no "
            "positive stiffness (the axial term, gravity on a tower, exceeds the bending "
            "stiffness): its ElastoDyn frequency is 0 Hz"
        )
    elif abs(m.shift) > tolerance:
        out.append(
            f"{m.target.name} ({m.target.label}): the fitted polynomial moves ElastoDyn's "
            f"frequency by {100 * m.shift:+.2f} % ({m.shape_rayleigh_frequency_hz:.4f} Hz for "
            f"the finite-element shape, {m.rayleigh_frequency_hz:.4f} Hz for the polynomial; "
            f"tolerance {100 * tolerance:g} %)"
        )
    if m.reference_mac < COUPLED_MAC:
        out.append(
            f"{m.target.name} ({m.target.label}): finite-element mode {m.mode + 1} is only "
            f"{100 * m.reference_mac:.0f} % the pure {m.target.label} shape (MAC) and carries "
            f"{100 * m.share:.0f} % of its energy as {m.target.family}: flap and edge couple "
            "more than ElastoDyn's uncoupled shapes describe"
        )
    return out
