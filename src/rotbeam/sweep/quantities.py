"""The quantities a sweep can compute: a registry, one entry and one kernel each.

A :class:`Quantity` says which axes it depends on (its dimensions), which variables it
produces (with units), its status names, its options (their defaults are read from the
signature of the function it wraps: one source of truth) and its default chunk size.
Its kernel computes one group of points that share a model (model, mode, hub)::

    kernel(model: HubBeamModel, points: dict[str, ndarray], options: dict)
        -> dict[str, ndarray]          # every variable and the status (int8)

Vectorised kernels (linear and exact frequencies) make one array call per group;
the others loop over the group's points. Adding a quantity is one registry entry.

Status convention: ``<status>`` holds an index into ``statuses``; values are NaN
exactly where the status is not in ``valued`` (the assembler enforces it).
"""

from __future__ import annotations

import dataclasses
import importlib
import importlib.util
import inspect
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from ..models.linear import Hub

from .. import _validate as v
from ..errors import InputError

__all__ = ["QUANTITIES", "Quantity", "Variable"]

Kernel = Callable[[Any, Mapping[str, np.ndarray], Mapping[str, Any]], dict[str, np.ndarray]]


@dataclass(frozen=True)
class Variable:
    """One output variable: name, units and a long name (NetCDF attributes).

    Parameters
    ----------
    name : str
        Variable name in the results.
    units : str
        UDUNITS string (``"1"`` for dimensionless).
    long_name : str
        What it is, in words.
    """

    name: str
    units: str
    long_name: str


def _resolve(target: str) -> Any:
    """``"module:attr"`` -> the object (imported on use)."""
    module, attr = target.split(":")
    return getattr(importlib.import_module(module), attr)


@dataclass(frozen=True)
class Quantity:
    """A computable quantity (see the module docstring for the kernel contract).

    Parameters
    ----------
    name, description : str
        Registry name and one line saying what it computes.
    dims : tuple of str
        Axes it depends on, in canonical order (``hub_radius`` stands for the radius
        axis either way it is given).
    variables : tuple of Variable
        Value variables (float64).
    status : str
        Name of the status variable (int8 index into ``statuses``).
    statuses : tuple of str
        The status vocabulary of the status variable.
    valued : frozenset of str
        Statuses whose points carry values.
    kernel : str
        ``"module:function"`` of the kernel (imported in the worker).
    function : str
        ``"module:attr"`` of the wrapped analysis: its keyword defaults
        are the option defaults, and its absence makes the quantity unavailable.
    option_names : tuple of str
        Keyword parameters of ``function`` exposed as options.
    nested : tuple of (str, str)
        ``(option table name, "module:Dataclass")``: sub-tables validated by a
        frozen options dataclass (e.g. ``SimulationOptions``).
    chunk_size : int
        Default points per chunk (about 0.1-2 s of work).
    bounds : dict
        Extra per-axis bounds ``{axis: (minimum, strict, maximum)}``.
    dims_option : callable, optional
        ``dims_option(options) -> dims`` when the options change the dimensions.
    extra : str, optional
        An optional dependency the quantity needs (importable module name).
    subject : {"beam", "blade"}
        What the kernel receives as ``model``: the hub-beam model, or the spec's blade
        (``rotbeam.blade.Blade``, pitch and scale axes applied).
    """

    name: str
    description: str
    dims: tuple[str, ...]
    variables: tuple[Variable, ...]
    status: str
    statuses: tuple[str, ...]
    valued: frozenset[str]
    kernel: str
    function: str
    option_names: tuple[str, ...] = ()
    nested: tuple[tuple[str, str], ...] = ()
    chunk_size: int = 1024
    bounds: Mapping[str, tuple] = field(default_factory=dict)
    dims_option: Callable[[dict], tuple[str, ...]] | None = None
    extra: str | None = None
    subject: str = "beam"

    def dims_for(self, options: dict) -> tuple[str, ...]:
        """The dimensions for resolved options.

        Parameters
        ----------
        options : dict
            Resolved options (:meth:`parse_options`).

        Returns
        -------
        tuple of str
            Axis names the quantity depends on, canonical order.
        """
        return self.dims_option(options) if self.dims_option else self.dims

    def check_available(self, where: str) -> None:
        """Refuse the quantity if its optional dependency is missing.

        Parameters
        ----------
        where : str
            Where the value comes from, for error messages (e.g. ``"quantities.linear"``).

        Raises
        ------
        InputError
            Naming the missing package.
        """
        if self.extra is not None and importlib.util.find_spec(self.extra) is None:
            raise InputError(
                f"{where}: needs the optional package {self.extra!r}, which is not installed"
            )

    def check_axis(self, where: str, axis: str, values: tuple) -> None:
        """Check an axis's values against this quantity's extra bounds.

        Parameters
        ----------
        where : str
            Where the value comes from, for error messages (e.g. ``"quantities.linear"``).
        axis : str
            Axis name.
        values : tuple
            Its values.

        Raises
        ------
        InputError
            Naming the first value out of range.
        """
        if axis in self.bounds:
            lo, strict, hi = self.bounds[axis]
            for i, x in enumerate(values):
                v.real(f"{where}[{i}] (for {self.name})", x, minimum=lo, strict=strict, maximum=hi)

    def parse_options(self, where: str, table: dict) -> dict[str, Any]:
        """Validate an options table and resolve every option.

        Parameters
        ----------
        where : str
            Where the value comes from, for error messages (e.g. ``"quantities.linear"``).
        table : dict
            The quantity's table of the specification.

        Returns
        -------
        dict
            Every option, defaults (those of the wrapped function) filled in.
        """
        allowed = set(self.option_names) | {n for n, _ in self.nested}
        v.no_unknown_keys(where, table, allowed | {"chunk_size"})
        params = inspect.signature(_resolve(self.function)).parameters
        out: dict[str, Any] = {}
        for name in self.option_names:
            default = params[name].default
            out[name] = _typed(f"{where}.{name}", table.get(name, default), default)
        for name, target in self.nested:
            cls = _resolve(target)
            sub = table.get(name, {})
            if not isinstance(sub, dict):
                raise InputError(f"{where}.{name}: expected a table, got {sub!r}")
            v.no_unknown_keys(f"{where}.{name}", sub, (f.name for f in dataclasses.fields(cls)))
            try:
                obj = cls(**sub)
            except InputError as exc:
                raise InputError(f"{where}.{name}.{exc}") from None
            out[name] = {k: _to_json(x) for k, x in dataclasses.asdict(obj).items()}
        return out


def _typed(where: str, value: Any, default: Any) -> Any:
    """Validate ``value`` against the type of the wrapped function's default."""
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise InputError(f"{where}: expected true or false, got {value!r}")
        return value
    if isinstance(default, int):
        return v.integer(where, value, minimum=1)
    if isinstance(default, (float, type(None))):
        return None if value is None else v.real(where, value, minimum=0.0)
    if isinstance(default, tuple):
        if not isinstance(value, (list, tuple)) or len(value) != len(default):
            raise InputError(f"{where}: expected {len(default)} numbers, got {value!r}")
        out = [v.real(f"{where}[{i}]", x, minimum=0.0) for i, x in enumerate(value)]
        if out != sorted(out) or len(set(out)) != len(out):
            raise InputError(f"{where}: must be increasing, got {value!r}")
        return out
    raise InputError(f"{where}: unsupported option")  # pragma: no cover


def _to_json(x: Any) -> Any:
    return ("inf" if x > 0 else "-inf") if isinstance(x, float) and math.isinf(x) else x


def _from_json(d: Mapping[str, Any]) -> dict[str, Any]:
    return {k: (float(x) if x in ("inf", "-inf") else x) for k, x in d.items()}


# --- kernels ---------------------------------------------------------------------------
def linear_kernel(model, points, options, *, hub: Hub = "held", prefix: str = ""):
    """Linear frequency of eq. (37) (held) or of the linearised eq. (36) (free hub)."""
    from ..models.linear import linear_frequencies

    r2 = linear_frequencies(model, points["speed_ratio"], hub=hub).frequency_squared_ratio
    stable = r2 > 0.0
    ratio = np.full(r2.shape, np.nan)
    ratio[stable] = np.sqrt(r2[stable])
    return {
        f"{prefix}linear_frequency_ratio": ratio,
        f"{prefix}linear_frequency_squared_ratio": r2,
        f"{prefix}linear_status": np.where(stable, 0, 1).astype(np.int8),
    }


def _codes(status: np.ndarray, names: tuple[str, ...]) -> np.ndarray:
    """Status names -> their index in ``names``: the compact code a sweep file stores
    (its ``flag_meanings`` list ``names``)."""
    out = np.zeros(status.shape, np.int8)
    for i, name in enumerate(names):
        out[status == name] = i
    return out


def free_linear_kernel(model, points, options):
    """:func:`linear_kernel` for the free hub."""
    return linear_kernel(model, points, options, hub="free", prefix="free_")


def period_integral_kernel(model, points, options):
    """Exact nonlinear frequency of eq. (38): one vectorised period-integral call."""
    from ..frequency.period import STATUS, period_integral_frequency

    eq = model.constant_speed()
    om2 = points["speed_ratio"] ** 2
    k1 = 1.0 - eq.eps1 * om2
    k3 = eq.eps4 - eq.eps2 * om2
    r = period_integral_frequency(k1, k3, eq.eps3, points["amplitude"], **options)
    return {"frequency_ratio": r.frequency_ratio, "frequency_status": _codes(r.status, STATUS)}


SPIN_UP_STATUS = ("ok", "statically_unstable", "failed")
_SPIN_VARS = (
    "frequency_ratio",
    "tip_amplitude",
    "peak_deflection",
    "final_speed_ratio",
    "energy_drift",
)


def spin_up_kernel(model, points, options):
    """Torque spin-up of eq. (36) to each target speed ratio; free hub afterwards."""
    from ..simulation import SimulationOptions, spin_up

    opts = dict(options)
    sim_options = SimulationOptions(**_from_json(opts.pop("options", {})))
    speeds = points["speed_ratio"]
    out = {f"spin_up_{n}": np.full(speeds.shape, np.nan) for n in _SPIN_VARS}
    status = np.zeros(speeds.shape, np.int8)
    for i, s in enumerate(speeds):
        r = spin_up(model, float(s), options=sim_options, **opts)
        summary = r.to_dict()
        status[i] = SPIN_UP_STATUS.index(r.status)
        if r.status == "ok":
            out["spin_up_frequency_ratio"][i] = summary["vibration_frequency_ratio"]
            out["spin_up_tip_amplitude"][i] = summary["tip_amplitude"]
            out["spin_up_peak_deflection"][i] = summary["peak_deflection"]
            out["spin_up_final_speed_ratio"][i] = summary["final_speed_ratio"]
            out["spin_up_energy_drift"][i] = summary["energy_drift"]
    out["spin_up_status"] = status
    return out


FORCED_STATUS = ("ok", "unbounded", "max_points", "failed")


def forced_kernel(model, points, options):
    """Peak of the forced response of eq. (40) (harmonic balance + continuation)."""
    from ..response import ContinuationOptions, frequency_response

    opts = dict(options)
    cont = ContinuationOptions(**_from_json(opts.pop("options", {})))
    opts["freq_range"] = tuple(opts["freq_range"])
    n = points["speed_ratio"].size
    amp, freq, stable = (np.full(n, np.nan) for _ in range(3))
    status = np.full(n, FORCED_STATUS.index("failed"), np.int8)
    for i in range(n):
        eq = model.constant_speed(float(points["speed_ratio"][i]))
        c = frequency_response(
            eq,
            force=float(points["force"][i]),
            damping=float(points["damping"][i]),
            options=cont,
            **opts,
        )
        if len(c) == 0 or c.status == "failed":
            continue
        j = int(np.argmax(c.amplitude))
        amp[i], freq[i], stable[i] = c.amplitude[j], c.frequency[j], float(c.stable[j])
        name = "unbounded" if c.amplitude[j] >= cont.max_amplitude else c.status
        status[i] = FORCED_STATUS.index(name if name in FORCED_STATUS else "failed")
    return {
        "forced_peak_amplitude": amp,
        "forced_peak_frequency_ratio": freq,
        "forced_peak_stable": stable,
        "forced_status": status,
    }


REFERENCE_STATUS = (
    "ok",
    "mixed",
    "solver_failed",
    "too_few_crossings",
    "fit_failed",
    "not_converged",
    "failed",
)
"""The statuses of :class:`rotbeam.reference.ReferenceResult` (``mixed`` has a value)."""


def reference_kernel(model, points, options):
    """Geometrically exact (Exudyn ANCF) free-vibration frequency, one point at a time.

    Model-independent: only the mode and the beam of ``model`` are used. The wall
    time is not stored (results must not depend on the machine).
    """
    from ..reference import ReferenceOptions, reference_frequency

    ref_options = ReferenceOptions(**_from_json(options.get("options", {})))
    n = points["speed_ratio"].size
    freq, tip, spread = (np.full(n, np.nan) for _ in range(3))
    status = np.full(n, REFERENCE_STATUS.index("solver_failed"), np.int8)
    for i in range(n):
        r = reference_frequency(
            model.coefficients.mode,
            float(points["speed_ratio"][i]),
            float(points["amplitude"][i]),
            options=ref_options,
            beam=model.beam,
        )
        status[i] = REFERENCE_STATUS.index(r.status)
        if r.success:
            freq[i], tip[i], spread[i] = r.frequency_ratio, r.tip_amplitude, r.spread
    return {
        "reference_frequency_ratio": freq,
        "reference_tip_amplitude": tip,
        "reference_spread": spread,
        "reference_status": status,
    }


BLADE_STATUS = ("ok", "statically_unstable")


def blade_frequency_kernel(blade, points, options):
    """Frequency (Hz) and flapwise energy share of blade mode ``blade_mode`` at ``rpm``
    (modes in ascending frequency at each speed; one assembly per blade)."""
    from ..modes.fem import Discretisation
    from ..modes.rotating import BladeSolver

    solver = BladeSolver(blade, Discretisation(**options["discretisation"]))
    rpm, mode = points["rpm"], points["blade_mode"].astype(int)
    freq = np.full(rpm.shape, np.nan)
    flap = np.full(rpm.shape, np.nan)
    status = np.zeros(rpm.shape, np.int8)
    for r in np.unique(rpm):
        at = rpm == r
        m = solver.modes(float(r), int(mode[at].max()))
        k = mode[at] - 1
        stable = m.frequency_squared[k] > 0.0
        freq[at] = np.where(stable, m.frequencies_hz[k], np.nan)
        flap[at] = m.participation[k, 0]
        status[at] = np.where(stable, 0, 1)
    return {"blade_frequency_hz": freq, "blade_flap_share": flap, "blade_status": status}


def _reference_dims(options: dict) -> tuple[str, ...]:
    free = options.get("options", {}).get("free_hub", False)
    return ("mode", "hub_radius") + (("hub_mass",) if free else ()) + ("speed_ratio", "amplitude")


# --- the registry ----------------------------------------------------------------------
_FR = "1 (omega / omega_n)"
_M = "rotbeam.sweep.quantities:"
_HELD = ("model", "mode", "hub_radius", "speed_ratio")

QUANTITIES: dict[str, Quantity] = {
    q.name: q
    for q in (
        Quantity(
            "linear_frequency",
            "linear frequency at a held hub speed (eq. 37)",
            _HELD,
            (
                Variable("linear_frequency_ratio", _FR, "linear frequency ratio, held hub speed"),
                Variable(
                    "linear_frequency_squared_ratio",
                    "1",
                    "(omega/omega_n)^2, held hub; <= 0 where statically unstable",
                ),
            ),
            "linear_status",
            ("ok", "statically_unstable"),
            frozenset({"ok"}),
            _M + "linear_kernel",
            "rotbeam.models.linear:linear_frequencies",
            chunk_size=1 << 18,
        ),
        Quantity(
            "free_linear_frequency",
            "linear frequency with the hub free after spin-up (eq. 36)",
            ("model", "mode", "hub_radius", "hub_mass", "speed_ratio"),
            (
                Variable("free_linear_frequency_ratio", _FR, "linear frequency ratio, free hub"),
                Variable("free_linear_frequency_squared_ratio", "1", "(omega/omega_n)^2, free hub"),
            ),
            "free_linear_status",
            ("ok", "statically_unstable"),
            frozenset({"ok"}),
            _M + "free_linear_kernel",
            "rotbeam.models.linear:linear_frequencies",
            chunk_size=1 << 18,
        ),
        Quantity(
            "nonlinear_frequency",
            "exact nonlinear frequency of eq. (38), held hub speed",
            _HELD + ("amplitude",),
            (Variable("frequency_ratio", _FR, "exact nonlinear frequency ratio, held hub speed"),),
            "frequency_status",
            ("ok", "no_periodic_orbit", "statically_unstable", "not_converged"),
            frozenset({"ok"}),
            _M + "period_integral_kernel",
            "rotbeam.frequency.period:period_integral_frequency",
            option_names=("tol", "max_nodes"),
            chunk_size=1 << 16,
        ),
        Quantity(
            "spin_up",
            "torque spin-up simulation of eq. (36), free hub after the pulse",
            ("model", "mode", "hub_radius", "hub_mass", "speed_ratio"),
            (
                Variable(
                    "spin_up_frequency_ratio",
                    _FR,
                    "vibration frequency after spin-up (spectral peak, free hub)",
                ),
                Variable(
                    "spin_up_tip_amplitude", "1", "spectral peak amplitude of q after spin-up"
                ),
                Variable("spin_up_peak_deflection", "1", "max |q| after the pulse (tip / l)"),
                Variable(
                    "spin_up_final_speed_ratio", "1", "mean hub speed after the pulse / omega_n"
                ),
                Variable("spin_up_energy_drift", "1", "max relative drift of the Jacobi integral"),
            ),
            "spin_up_status",
            SPIN_UP_STATUS,
            frozenset({"ok"}),
            _M + "spin_up_kernel",
            "rotbeam.simulation:spin_up",
            option_names=("duration", "pulse_duration"),
            nested=(("options", "rotbeam.simulation:SimulationOptions"),),
            chunk_size=64,
            bounds={"speed_ratio": (0.0, True, 20.0)},
        ),
        Quantity(
            "forced_response",
            "peak of the forced response of eq. (40), held hub speed",
            _HELD + ("damping", "force"),
            (
                Variable("forced_peak_amplitude", "1", "largest max|q| on the response curve"),
                Variable(
                    "forced_peak_frequency_ratio",
                    "1 (w / omega_n)",
                    "excitation frequency of the peak",
                ),
                Variable("forced_peak_stable", "1", "1 if the peak point is Floquet-stable"),
            ),
            "forced_status",
            FORCED_STATUS,
            frozenset({"ok", "unbounded", "max_points"}),
            _M + "forced_kernel",
            "rotbeam.response:frequency_response",
            option_names=(
                "harmonics",
                "odd_only",
                "freq_range",
                "stability",
                "floquet_steps",
                "stability_tolerance",
            ),
            nested=(("options", "rotbeam.response:ContinuationOptions"),),
            chunk_size=8,
        ),
        Quantity(
            "reference_frequency",
            "geometrically exact reference (Exudyn ANCF beam), "
            "model-independent; held hub speed unless options.free_hub",
            ("mode", "hub_radius", "speed_ratio", "amplitude"),
            (
                Variable(
                    "reference_frequency_ratio",
                    _FR,
                    "reference nonlinear frequency ratio (geometrically exact beam)",
                ),
                Variable("reference_tip_amplitude", "1", "measured max |tip deflection| / l"),
                Variable("reference_spread", "1", "half-period spread (mode-mixing indicator)"),
            ),
            "reference_status",
            REFERENCE_STATUS,
            frozenset({"ok", "mixed"}),
            _M + "reference_kernel",
            "rotbeam.reference:reference_frequency",
            nested=(("options", "rotbeam.reference:ReferenceOptions"),),
            chunk_size=1,
            bounds={"amplitude": (0.0, True, 1.0)},
            dims_option=_reference_dims,
            extra="exudyn",
        ),
        Quantity(
            "blade_frequency",
            "linear frequency of a real blade (finite elements), held rotor speed",
            ("pitch", "stiffness_scale", "mass_scale", "blade_mode", "rpm"),
            (
                Variable("blade_frequency_hz", "Hz", "natural frequency of the blade mode"),
                Variable("blade_flap_share", "1", "flapwise share of the mode's kinetic energy"),
            ),
            "blade_status",
            BLADE_STATUS,
            frozenset({"ok"}),
            _M + "blade_frequency_kernel",
            "rotbeam.modes.rotating:blade_modes",
            nested=(("discretisation", "rotbeam.modes.fem:Discretisation"),),
            chunk_size=256,
            subject="blade",
        ),
    )
}
"""Every quantity a sweep can compute, keyed by the name used in ``[quantities]``."""


def kernel_of(quantity: Quantity) -> Kernel:
    """The kernel function of ``quantity`` (imported on use)."""
    return _resolve(quantity.kernel)
