"""Exact-beam frequencies of a real blade: the interface between the geometrically exact
reference and the models' adjudication (:func:`rotbeam.frequency.blade.adjudicate_blade`).

The reference produces one :class:`ExactBeamPoint` per (direction, mode, rotor speed,
tip deflection); the adjudication computes each shortening model's frequency at the same
point and its error.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

from .. import _validate as v
from ..blade.description import Blade
from ..errors import InputError

__all__ = ["DIRECTIONS", "ExactBeamPoint", "adjudication_grid"]

DIRECTIONS = ("flap", "edge")


@dataclass(frozen=True)
class ExactBeamPoint:
    """One frequency of the geometrically exact blade at a held rotor speed.

    Parameters
    ----------
    direction : {"flap", "edge"}
        Bending direction of the mode (out of, or in, the plane of rotation).
    mode : int
        Mode number within the direction, >= 1: ``("edge", 1)`` is "1st edge", the label
        of ``rotbeam campbell``.
    rpm : float
        Held rotor speed (rpm), >= 0.
    tip_deflection_m : float
        Initial (= maximum) tip deflection of the free vibration (m), >= 0.
    frequency_hz : float or None
        Measured frequency (Hz), > 0; ``None`` unless ``status == "ok"``.
    status : str
        ``"ok"`` or why there is no value (``"mixed"``, ``"failed"``, ...).
    mixing : float or None
        The reference's measure of how far the motion is from one clean line (-).
    linear_frequency_hz : float or None
        The exact blade's own small-amplitude limit of this mode at this speed (Hz).
    shift_rel : float or None
        ``frequency_hz / linear_frequency_hz - 1`` (-): the amplitude effect.
    uncertainty_rel : float or None
        Bound of the relative error of ``frequency_hz`` (-).
    shift_uncertainty_rel : float or None
        Bound of the error of ``shift_rel`` (-).
    """

    direction: str
    mode: int
    rpm: float
    tip_deflection_m: float
    frequency_hz: float | None
    status: str = "ok"
    mixing: float | None = None
    linear_frequency_hz: float | None = None
    shift_rel: float | None = None
    uncertainty_rel: float | None = None
    shift_uncertainty_rel: float | None = None

    def __post_init__(self) -> None:
        if self.direction not in DIRECTIONS:
            raise InputError(f"direction: must be 'flap' or 'edge', got {self.direction!r}")
        object.__setattr__(self, "mode", v.integer("mode", self.mode, minimum=1))
        object.__setattr__(self, "rpm", v.real("rpm", self.rpm, minimum=0.0, strict=False))
        object.__setattr__(
            self,
            "tip_deflection_m",
            v.real("tip_deflection_m", self.tip_deflection_m, minimum=0.0, strict=False),
        )
        if self.status == "ok":
            if self.frequency_hz is None or not math.isfinite(self.frequency_hz):
                raise InputError("frequency_hz: required (finite, > 0) when status is 'ok'")
            object.__setattr__(
                self, "frequency_hz", v.real("frequency_hz", self.frequency_hz, minimum=0.0)
            )
        elif self.frequency_hz is not None:
            raise InputError(f"frequency_hz: must be None when status is {self.status!r}")

    @property
    def label(self) -> str:
        """The mode's label, as ``rotbeam campbell`` names it ("1st edge")."""
        from ..modes.rotating import ordinal

        return f"{ordinal(self.mode)} {self.direction}"

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    def to_dict(self) -> dict[str, Any]:
        return {**asdict(self), "label": self.label}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> ExactBeamPoint:
        """Read back :meth:`to_dict` (``label`` is derived and ignored)."""
        keys = (
            "direction",
            "mode",
            "rpm",
            "tip_deflection_m",
            "frequency_hz",
            "status",
            "mixing",
            "linear_frequency_hz",
            "shift_rel",
            "uncertainty_rel",
            "shift_uncertainty_rel",
        )
        unknown = set(data) - set(keys) - {"label"}
        if unknown:
            raise InputError(f"exact-beam point: unknown key {sorted(unknown)[0]!r}")
        return cls(**{k: data[k] for k in keys if k in data})


def adjudication_grid(
    blade: Blade,
    *,
    rated_rpm: float | None = None,
    modes: tuple[int, ...] = (1, 2),
    speed_fractions: tuple[float, ...] = (0.0, 0.5, 1.0),
    tip_fractions: tuple[float, ...] = (0.01, 0.05, 0.1),
) -> list[dict[str, Any]]:
    """The points at which the exact blade is wanted: flap and edge, ``modes``, at
    ``speed_fractions`` of the rated speed, tip deflections ``tip_fractions`` of ``L``.

    The defaults are the NREL 5MW adjudication: modes 1-2 at 0, half and full rated
    speed, up to 10 % of ``L`` (the smallest deflection is the reference of each
    amplitude dependence). Returns ``{"direction", "mode", "label", "rpm",
    "tip_deflection_m"}`` records; the reference answers each with an
    :class:`ExactBeamPoint`.
    """
    rated = blade.rotor_speed if rated_rpm is None else rated_rpm
    if rated is None:
        raise InputError("rated_rpm: the blade file names no rotor speed; give one (rpm)")
    rated = v.real("rated_rpm", rated, minimum=0.0, strict=False)
    for f in tip_fractions:
        v.real("tip_fractions", f, minimum=0.0, maximum=0.5, strict=False)
    from ..modes.rotating import ordinal

    return [
        {
            "direction": d,
            "mode": int(m),
            "label": f"{ordinal(int(m))} {d}",
            "rpm": float(s * rated),
            "tip_deflection_m": float(f * blade.length),
        }
        for d in DIRECTIONS
        for m in modes
        for s in speed_fractions
        for f in tip_fractions
    ]
