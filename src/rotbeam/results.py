"""The one base of every result: status, message, success, to_dict, save, load and plot.

Every analysis returns a frozen dataclass derived from :class:`Result`. A numerical
failure is data: ``status`` is one name of :mod:`rotbeam.status` (one vocabulary, one
encoding: the strings) and ``message`` says what happened in words. ``to_dict`` is the
JSON form (the payload of the command's ``--json``): keys carry their unit (``_hz``,
``_rpm``, ``_m``, ``_s``, ``_rad_s``), declared once per class in :attr:`Result.UNITS`;
``save`` writes it, arrays included, and ``load`` reads it back to an equal object.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from .errors import InputError
from .status import OK, USABLE

__all__ = ["Result"]


class Result:
    """Base of the result dataclasses (a mixin: subclasses are frozen dataclasses).

    Subclasses have the fields ``status`` (a name of :mod:`rotbeam.status`) and
    ``message``; :attr:`UNITS` maps a field to its JSON key where the field has a unit;
    :attr:`SERIES` names the array fields that :meth:`to_dict` leaves out (long series,
    written by :meth:`save`).
    """

    UNITS: ClassVar[Mapping[str, str]] = {}
    """Field name -> JSON key with its unit suffix (``"omega_n": "omega_n_rad_s"``)."""
    SERIES: ClassVar[tuple[str, ...]] = ()
    """Array fields left out of :meth:`to_dict` (kept by :meth:`save`)."""

    status: str
    message: str

    @property
    def success(self) -> bool:
        """Whether the computation succeeded: ``status == "ok"``."""
        return self.status == OK

    @property
    def usable(self) -> bool:
        """Whether the values can be used: ``ok``, or flagged but valid
        (:data:`rotbeam.status.USABLE`: ``mixed``, ``max_points``)."""
        return self.status in USABLE

    def to_dict(self) -> dict[str, Any]:
        """The JSON form: every field but :attr:`SERIES`, keys with their units.

        Returns
        -------
        dict
            Field values (arrays as lists, non-finite floats as ``None``), keyed by
            :attr:`UNITS` where a field has a unit.
        """
        return {
            self.UNITS.get(f.name, f.name): _plain(getattr(self, f.name))
            for f in dataclasses.fields(self)  # type: ignore[arg-type]
            if f.name not in self.SERIES
        }

    def save(self, path: str | Path) -> Path:
        """Write the result, series included, as JSON (atomically).

        Parameters
        ----------
        path : str or Path
            The file.

        Returns
        -------
        Path
            The file written.
        """
        from .io import write_json

        data = self.to_dict()
        for name in self.SERIES:
            data[self.UNITS.get(name, name)] = _plain(getattr(self, name))
        return write_json(Path(path), {"type": type(self).__name__, **data})

    @classmethod
    def load(cls, path: str | Path) -> Any:
        """Read a result written by :meth:`save`.

        Parameters
        ----------
        path : str or Path
            The file.

        Returns
        -------
        Result
            An equal object (arrays as float arrays).
        """
        data = json.loads(Path(path).read_text(encoding="utf-8"))
        if not isinstance(data, dict) or data.get("type") != cls.__name__:
            kind = data.get("type") if isinstance(data, dict) else type(data).__name__
            raise InputError(f"{path}: not a {cls.__name__} (a {kind!r} file)")
        kwargs = {}
        for f in dataclasses.fields(cls):  # type: ignore[arg-type]
            key = cls.UNITS.get(f.name, f.name)
            if key in data:  # the rest of the payload is derived (physical units, peaks)
                kwargs[f.name] = _revive(data[key], f)
        return cls(**kwargs)

    def plot(self, **kwargs: Any) -> Any:
        """The result's figure (a Matplotlib figure outside pyplot).

        Parameters
        ----------
        **kwargs
            Figure options of the subclass.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        raise NotImplementedError(f"{type(self).__name__} has no figure")


def _plain(value: Any) -> Any:
    """JSON-ready: arrays and tuples to lists, numpy scalars to Python, NaN/inf to None."""
    if isinstance(value, np.ndarray):
        return [_plain(x) for x in value.tolist()] if value.ndim else _plain(value.item())
    if isinstance(value, (list, tuple)):
        return [_plain(x) for x in value]
    if isinstance(value, dict):
        return {k: _plain(x) for k, x in value.items()}
    if isinstance(value, np.generic):
        return _plain(value.item())
    if isinstance(value, float) and not np.isfinite(value):
        return None
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return _plain(value.to_dict() if hasattr(value, "to_dict") else dataclasses.asdict(value))
    return value


def _revive(value: Any, f: dataclasses.Field) -> Any:
    """A JSON value back into its field's type: lists of numbers to arrays."""
    kind = str(f.type)
    if value is None:
        return None if "None" in kind else float("nan")
    if isinstance(value, list) and "ndarray" in kind:
        return np.array(value, dtype=float)  # None (a non-finite value) becomes NaN
    if isinstance(value, list) and "tuple" in kind:
        return tuple(value)
    return value
