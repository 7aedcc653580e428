"""BModes blade input: the main file (``.bmi``) and the section-properties file it names.

The main file holds one ``value  name  description`` entry per line; we read the
entries by name (``rot_rpm``, ``radius``, ``hub_rad``, ``precone``, ``bl_thp``, the
tip-mass block, ``sec_props_file`` and the property multipliers), so an error names
the line. The section file's table is read by its column header (``sec_loc str_tw
tw_iner mass_den flp_iner edge_iner flp_stff edge_stff tor_stff axial_stff cg_offst
sc_offst tc_offst``). ``radius`` is the tip radius along the blade axis; stations
``sec_loc`` are ``r/L`` from the hub radius (BModes user's guide conventions).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import InputError
from .description import Blade, IgnoredInput

__all__ = ["read_bmodes"]

_NUMBERS = (
    "beam_type rot_rpm rpm_mult radius hub_rad precone bl_thp hub_conn tip_mass cm_loc "
    "cm_axial ixx_tip iyy_tip izz_tip ixy_tip izx_tip iyz_tip sec_mass_mult flp_iner_mult "
    "lag_iner_mult flp_stff_mult edge_stff_mult tor_stff_mult axial_stff_mult cg_offst_mult "
    "sc_offst_mult tc_offst_mult"
).split()
_REQUIRED = ("beam_type", "rot_rpm", "radius", "hub_rad", "precone", "bl_thp", "hub_conn")
_COLUMNS = (
    "sec_loc str_tw tw_iner mass_den flp_iner edge_iner flp_stff edge_stff tor_stff "
    "axial_stff cg_offst sc_offst tc_offst"
).split()


def _main_entries(path: Path) -> dict[str, tuple[str, int]]:
    """``name -> (value text, line number)`` for the entries we use."""
    try:
        lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError as exc:
        raise InputError(f"BModes file {path}: {exc.strerror or exc}") from None
    found: dict[str, tuple[str, int]] = {}
    for number, line in enumerate(lines, start=1):
        tokens = line.split()
        if len(tokens) < 2:
            continue
        key = tokens[1].rstrip(":")
        if (key in _NUMBERS or key == "sec_props_file") and key not in found:
            found[key] = (tokens[0], number)
    return found


def _number(path: Path, entries: dict[str, tuple[str, int]], key: str, default: float) -> float:
    if key not in entries:
        if key in _REQUIRED:
            raise InputError(f"BModes file {path}: {key}: missing entry")
        return default
    text, line = entries[key]
    try:
        value = float(text.replace("d", "e").replace("D", "e"))
    except ValueError:
        raise InputError(
            f"BModes file {path} line {line}: {key}: expected a number, got {text!r}"
        ) from None
    if not np.isfinite(value):
        raise InputError(f"BModes file {path} line {line}: {key}: must be finite")
    return value


def _section_table(path: Path) -> dict[str, np.ndarray]:
    try:
        lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError as exc:
        raise InputError(f"BModes section file {path}: {exc.strerror or exc}") from None
    n_secs = None
    header_line = None
    for number, line in enumerate(lines, start=1):
        tokens = line.split()
        if len(tokens) >= 2 and tokens[1].rstrip(":") == "n_secs":
            try:
                n_secs = int(tokens[0])
            except ValueError:
                raise InputError(
                    f"BModes section file {path} line {number}: n_secs: expected an integer, "
                    f"got {tokens[0]!r}"
                ) from None
        if tokens and tokens[0] == "sec_loc":
            header_line = number
            break
    if header_line is None:
        raise InputError(f"BModes section file {path}: no table header starting with 'sec_loc'")
    names = lines[header_line - 1].split()
    missing = [c for c in _COLUMNS if c not in names]
    if missing:
        raise InputError(
            f"BModes section file {path} line {header_line}: missing column {missing[0]}"
        )
    rows: list[list[float]] = []
    # the units line follows the header; data rows until the first non-numeric line
    for number in range(header_line + 2, len(lines) + 1):
        tokens = lines[number - 1].split()
        if not tokens:
            if rows:
                break
            continue
        if len(tokens) < len(names):
            raise InputError(
                f"BModes section file {path} line {number}: expected {len(names)} values, "
                f"got {len(tokens)}"
            )
        try:
            rows.append([float(t) for t in tokens[: len(names)]])
        except ValueError:
            if not rows:
                raise InputError(
                    f"BModes section file {path} line {number}: expected numbers"
                ) from None
            break
        if n_secs is not None and len(rows) == n_secs:
            break
    if n_secs is not None and len(rows) != n_secs:
        raise InputError(
            f"BModes section file {path}: n_secs = {n_secs} but {len(rows)} rows found"
        )
    table = np.array(rows)
    return {name: table[:, i] for i, name in enumerate(names)}


def read_bmodes(path: str | Path) -> Blade:
    """Read a BModes blade: main file ``path`` (``.bmi``) and its section-properties file.

    The property multipliers of the main file are applied. Unused inputs (centre of
    gravity, shear-centre and tension-centre offsets, the tip mass's offsets, products
    of inertia and torsional inertia, axial and torsional stiffness) are listed in
    :attr:`Blade.ignored`; the finite-element mesh (``nselt``, ``el_loc``) is not an
    input of the blade: rotbeam chooses its own.

    Raises
    ------
    InputError
        A missing entry, an entry that is not a number, a tower deck (``beam_type`` 2),
        a root other than a cantilever (``hub_conn`` 1), or a bad section table; the
        message names the file and the line.
    """
    path = Path(path)
    entries = _main_entries(path)

    def num(key: str, default: float = 0.0) -> float:
        return _number(path, entries, key, default)

    beam_type = num("beam_type")
    if beam_type != 1:
        line = entries["beam_type"][1]
        raise InputError(
            f"BModes file {path} line {line}: beam_type: must be 1 (blade), got {beam_type:g}"
        )
    hub_conn = num("hub_conn")
    if hub_conn != 1:
        line = entries["hub_conn"][1]
        raise InputError(
            f"BModes file {path} line {line}: hub_conn: only 1 (cantilever root) is "
            f"supported, got {hub_conn:g}"
        )
    if "sec_props_file" not in entries:
        raise InputError(f"BModes file {path}: sec_props_file: missing entry")
    section_path = path.parent / entries["sec_props_file"][0].strip("'\"")
    t = _section_table(section_path)
    mult = {key: num(key, 1.0) for key in _NUMBERS if key.endswith("_mult")}
    radius, hub_rad = num("radius"), num("hub_rad")
    if radius <= hub_rad:
        line = entries["radius"][1]
        raise InputError(
            f"BModes file {path} line {line}: radius: the tip radius must exceed hub_rad "
            f"({hub_rad:g} m), got {radius:g}"
        )
    ignored = [
        IgnoredInput(f"{name}", float(np.max(np.abs(t[name]))) * mult[f"{name}_mult"], reason)
        for name, reason in (
            ("cg_offst", "mass centre taken on the elastic axis"),
            ("sc_offst", "shear centre taken on the elastic axis"),
            ("tc_offst", "tension centre taken on the elastic axis"),
        )
    ]
    ignored += [
        IgnoredInput(
            "axial_stff",
            float(np.max(t["axial_stff"])) * mult["axial_stff_mult"],
            "blade taken inextensible",
            warn=False,
        ),
        IgnoredInput(
            "tor_stff",
            float(np.max(t["tor_stff"])) * mult["tor_stff_mult"],
            "sections taken torsionally rigid (no torsion modes)",
            warn=False,
        ),
    ]
    ignored += [
        IgnoredInput(key, abs(num(key)), reason)
        for key, reason in (
            ("cm_loc", "tip mass taken on the blade axis"),
            ("cm_axial", "tip mass taken at the tip"),
            ("izz_tip", "no torsion degree of freedom"),
            ("ixy_tip", "tip inertia taken about its principal axes"),
            ("izx_tip", "tip inertia taken about its principal axes"),
            ("iyz_tip", "tip inertia taken about its principal axes"),
        )
    ]
    try:
        return Blade(
            span=t["sec_loc"],
            mass_per_length=t["mass_den"] * mult["sec_mass_mult"],
            flap_stiffness=t["flp_stff"] * mult["flp_stff_mult"],
            edge_stiffness=t["edge_stff"] * mult["edge_stff_mult"],
            twist=t["str_tw"],
            torsion_stiffness=t["tor_stff"] * mult["tor_stff_mult"],
            flap_inertia=t["flp_iner"] * mult["flp_iner_mult"],
            edge_inertia=t["edge_iner"] * mult["lag_iner_mult"],
            inertia_twist=t["tw_iner"],
            length=radius - hub_rad,
            hub_radius=hub_rad,
            precone=num("precone"),
            pitch=num("bl_thp"),
            tip_mass=num("tip_mass"),
            tip_flap_inertia=num("iyy_tip"),
            tip_edge_inertia=num("ixx_tip"),
            rotor_speed=num("rot_rpm") * num("rpm_mult", 1.0),
            name=path.stem,
            source=str(path),
            ignored=tuple(ignored),
        )
    except InputError as exc:
        raise InputError(f"BModes file {path}: {exc}") from None
