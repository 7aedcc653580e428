"""OpenFAST ElastoDyn input: the main file, and the blade or tower file it names.

Every layout in use is read **by label and by column name** (:mod:`.fast_text`): the
main file of ElastoDyn v1.00 to v1.03 (v1.03 adds lines that position-based readers
trip over), blade files with and without the older ``PitchAxis`` column, and tower files
with the four columns of today or the ten of older ones. A column rotbeam does not use
is listed with its largest value.

From the main file: ``TipRad``, ``HubRad``, ``PreCone(1)``, ``BlPitch(1)``,
``TipMass(1)`` and ``RotSpeed`` for the blade; ``TowerHt``, ``TowerBsHt`` and the
rotor-nacelle assembly (masses, centres and inertias) as the tower-top mass for the
tower. From the blade file the stations ``BlFract``, ``StrcTwst``, ``BMassDen``,
``FlpStff``, ``EdgStff``; from the tower file ``HtFract``, ``TMassDen``, ``TwFAStif``,
``TwSSStif``. The distributed adjustment factors (``AdjBlMs``, ``AdjFlSt``,
``AdjEdSt``; ``AdjTwMa``, ``AdjFASt``, ``AdjSSSt``) are applied as ElastoDyn applies
them; the modal stiffness tuners (``FlStTunr``, ``FAStTunr``, ``SSStTunr``) act on
ElastoDyn's own modes and are listed, not applied. The polynomial mode shapes are
ElastoDyn's approximation of the modes rotbeam computes, so they are not inputs.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..errors import InputError
from .description import Blade
from .fast_text import FastFile, Table
from .fields import Adjustment, IgnoredInput

__all__ = ["read_elastodyn"]

_BLADE_USED = ("BlFract", "StrcTwst", "BMassDen", "FlpStff", "EdgStff")
_BLADE_UNUSED = {
    "PitchAxis": "the aerodynamic pitch axis (an AeroDyn input); no effect on the structure",
    "AeroCent": "the aerodynamic centre (an aerodynamic input); no effect on the structure",
    "GJStff": "ElastoDyn has no torsion; sections taken torsionally rigid",
    "EAStff": "ElastoDyn has no stretch; blade taken inextensible",
    "Alpha": "blade flap-twist coupling of FAST 7; not modelled",
    "FlpIner": "section inertia ElastoDyn does not use",
    "EdgIner": "section inertia ElastoDyn does not use",
    "PrecrvRef": "pre-curve ElastoDyn does not use; the blade is straight",
    "PreswpRef": "pre-sweep ElastoDyn does not use; the blade is straight",
    "FlpcgOf": "flapwise mass-centre offset ElastoDyn does not use",
    "EdgcgOf": "edgewise mass-centre offset ElastoDyn does not use",
    "FlpEAOf": "flapwise elastic-axis offset ElastoDyn does not use",
    "EdgEAOf": "edgewise elastic-axis offset ElastoDyn does not use",
}
_TOWER_USED = ("HtFract", "TMassDen", "TwFAStif", "TwSSStif")
_TOWER_UNUSED = {
    "TwGJStif": "ElastoDyn has no tower torsion; sections taken torsionally rigid",
    "TwEAStif": "ElastoDyn has no tower stretch; tower taken inextensible",
    "TwFAIner": "section inertia ElastoDyn does not use",
    "TwSSIner": "section inertia ElastoDyn does not use",
    "TwFAcgOf": "fore-aft mass-centre offset ElastoDyn does not use",
    "TwSScgOf": "side-side mass-centre offset ElastoDyn does not use",
}


_BLADE_NAMES = {
    "span": "BlFract",
    "mass_per_length": "BMassDen",
    "flap_stiffness": "FlpStff",
    "edge_stiffness": "EdgStff",
    "twist": "StrcTwst",
    "precone": "PreCone(1)",
    "pitch": "BlPitch(1)",
    "tip_mass": "TipMass(1)",
    "rotor_speed": "RotSpeed",
}
_TOWER_NAMES = {
    "span": "HtFract",
    "mass_per_length": "TMassDen",
    "flap_stiffness": "TwFAStif",
    "edge_stiffness": "TwSSStif",
    "tip_mass": "tower-top mass",
}


def _renamed(message: str, names: dict[str, str]) -> str:
    """A validation message with rotbeam's field name replaced by the file's."""
    head, sep, rest = message.partition(":")
    base, bracket, index = head.partition("[")
    return f"{names.get(base, base)}{bracket}{index}{sep}{rest}"


def read_elastodyn(path: str | Path, *, part: str = "blade") -> Blade:
    """Read a blade or the tower from an ElastoDyn main file and the file it names.

    Parameters
    ----------
    path : str or Path
        The ElastoDyn main file.
    part : {"blade", "tower"}
        Blade 1 (``BldFile1``) or the tower (``TwrFile``) with the rotor-nacelle
        assembly as its top mass.

    Returns
    -------
    Blade
        The description, with the unused columns and the tuners listed.

    Raises
    ------
    InputError
        A missing entry or column, a value that is not a number or out of range; the
        message names the file and the line.
    """
    path = Path(path)
    main = FastFile(path, "ElastoDyn file")
    if part == "tower":
        return _tower(main)
    if part != "blade":
        raise InputError(f"part: must be 'blade' or 'tower', got {part!r}")
    return _blade(main)


def _sub(main: FastFile, labels: tuple[str, ...], what: str) -> FastFile:
    name = main.text(*labels).replace("\\", "/")
    if not name or name.lower() in ("none", "unused"):
        raise InputError(f"ElastoDyn file {main.path}: {labels[0]}: no {what} file named")
    return FastFile(main.path.parent / name, f"ElastoDyn {what} file")


def _count(f: FastFile, label: str) -> int:
    value = f.real(label)
    if value != int(value) or value < 2:
        e = f.entry(label)
        raise InputError(
            f"{f.what} {f.path} line {e.line}: {label}: must be an integer >= 2, got {value:g}"
        )
    return int(value)


def _unused(table: Table, used: tuple[str, ...], known: dict[str, str]) -> list[IgnoredInput]:
    out = []
    lowered = {u.lower() for u in used}
    for name in table.names:
        if name.lower() in lowered:
            continue
        reason = known.get(name, "a column rotbeam does not know; not used")
        out.append(IgnoredInput(name, float(np.max(np.abs(table.columns[name]))), reason))
    return out


def _column(table: Table, name: str) -> np.ndarray:
    for key, values in table.columns.items():
        if key.lower() == name.lower():
            return values
    raise InputError(f"table: no {name} column")  # pragma: no cover (checked on reading)


def _factor(f: FastFile, label: str, effect: str, applied: bool) -> Adjustment:
    value = f.real(label, default=1.0)
    if applied and value <= 0.0:
        e = f.entry(label)
        raise InputError(f"{f.what} {f.path} line {e.line}: {label}: must be > 0, got {value:g}")
    return Adjustment(label, value, applied, effect)


def _blade(main: FastFile) -> Blade:
    bf = _sub(main, ("BldFile1", "BldFile(1)"), "blade")
    n = _count(bf, "NBlInpSt")
    table = bf.table("BlFract", _BLADE_USED, n)
    adj = [
        _factor(bf, "AdjBlMs", "multiplies BMassDen", True),
        _factor(bf, "AdjFlSt", "multiplies FlpStff", True),
        _factor(bf, "AdjEdSt", "multiplies EdgStff", True),
    ]
    for k in (1, 2):
        adj.append(
            _factor(
                bf,
                f"FlStTunr({k})",
                f"ElastoDyn multiplies the modal stiffness of its flap mode {k} by it, "
                f"raising that frequency by its square root; rotbeam's modes exclude it",
                False,
            )
        )
    tip_rad, hub_rad = main.real("TipRad"), main.real("HubRad")
    if tip_rad <= hub_rad:
        e = main.entry("TipRad")
        raise InputError(
            f"ElastoDyn file {main.path} line {e.line}: TipRad: must exceed HubRad "
            f"({hub_rad:g} m), got {tip_rad:g}"
        )
    ignored = _unused(table, _BLADE_USED, _BLADE_UNUSED)
    ignored.append(
        IgnoredInput(
            "BldFl1Sh/BldFl2Sh/BldEdgSh",
            0.0,
            "ElastoDyn's polynomial mode shapes are replaced by the computed modes",
            warn=False,
        )
    )
    scale = {a.name: a.value for a in adj}
    try:
        return Blade(
            span=_column(table, "BlFract"),
            mass_per_length=_column(table, "BMassDen") * scale["AdjBlMs"],
            flap_stiffness=_column(table, "FlpStff") * scale["AdjFlSt"],
            edge_stiffness=_column(table, "EdgStff") * scale["AdjEdSt"],
            twist=_column(table, "StrcTwst"),
            length=tip_rad - hub_rad,
            hub_radius=hub_rad,
            precone=main.real("PreCone(1)"),
            pitch=main.real("BlPitch(1)"),
            tip_mass=main.real("TipMass(1)", default=0.0),
            rotor_speed=abs(main.real("RotSpeed", default=0.0)),
            name=main.path.stem,
            source=str(main.path),
            ignored=tuple(ignored),
            adjustments=tuple(adj),
            source_format="elastodyn",
        )
    except InputError as exc:
        raise InputError(
            f"ElastoDyn blade file {bf.path}: {_renamed(str(exc), _BLADE_NAMES)}"
        ) from None


def _blade_mass_and_moments(main: FastFile) -> tuple[float, float, float]:
    """Mass (kg), first (kg m) and second (kg m^2) moments about the rotor apex of one
    blade (tip mass included), from its ElastoDyn blade file."""
    b = _blade(main)
    r = b.hub_radius + b.length * b.span
    m = b.mass_per_length
    # exact for properties linear between stations: 3-point Gauss on each interval
    g, w = np.polynomial.legendre.leggauss(3)
    m0 = m1 = m2 = 0.0
    for a, c, ma, mc in zip(r[:-1], r[1:], m[:-1], m[1:]):
        x = 0.5 * (a + c) + 0.5 * (c - a) * g
        mm = ma + (mc - ma) * (x - a) / (c - a) if c > a else np.full(3, ma)
        h = 0.5 * (c - a) * w
        m0 += float(np.sum(h * mm))
        m1 += float(np.sum(h * mm * x))
        m2 += float(np.sum(h * mm * x * x))
    tip = b.tip_mass
    return m0 + tip, m1 + tip * b.tip_radius, m2 + tip * b.tip_radius**2


def _tower(main: FastFile) -> Blade:
    tf = _sub(main, ("TwrFile",), "tower")
    n = _count(tf, "NTwInpSt")
    table = tf.table("HtFract", _TOWER_USED, n)
    adj = [
        _factor(tf, "AdjTwMa", "multiplies TMassDen", True),
        _factor(tf, "AdjFASt", "multiplies TwFAStif", True),
        _factor(tf, "AdjSSSt", "multiplies TwSSStif", True),
    ]
    for which, label in (("fore-aft", "FAStTunr"), ("side-side", "SSStTunr")):
        for k in (1, 2):
            adj.append(
                _factor(
                    tf,
                    f"{label}({k})",
                    f"ElastoDyn multiplies the modal stiffness of its {which} mode {k} by "
                    "it; rotbeam's modes exclude it",
                    False,
                )
            )
    height, base = main.real("TowerHt"), main.real("TowerBsHt", default=0.0)
    if height <= base:
        e = main.entry("TowerHt")
        raise InputError(
            f"ElastoDyn file {main.path} line {e.line}: TowerHt: must exceed TowerBsHt "
            f"({base:g} m), got {height:g}"
        )
    rna = _rna(main)
    ignored = _unused(table, _TOWER_USED, _TOWER_UNUSED)
    lateral = rna.pop("lateral_offset", 0.0)
    if lateral:
        ignored.append(
            IgnoredInput(
                "NacCMyn",
                abs(lateral),
                "lateral offset of the tower-top mass centre (m): BModes' top mass is offset "
                "fore-aft only, so it is taken on the tower's fore-aft plane",
            )
        )
    ignored.append(
        IgnoredInput(
            "rotor-nacelle inertia",
            0.0,
            "the rotor is lumped with the nacelle into one rigid top mass (blades as a "
            "rigid disc, no shaft tilt in the inertia, as BModes users do)",
            warn=False,
        )
    )
    scale = {a.name: a.value for a in adj}
    try:
        return Blade(
            span=_column(table, "HtFract"),
            mass_per_length=_column(table, "TMassDen") * scale["AdjTwMa"],
            flap_stiffness=_column(table, "TwFAStif") * scale["AdjFASt"],
            edge_stiffness=_column(table, "TwSSStif") * scale["AdjSSSt"],
            twist=np.zeros(n),
            length=height - base,
            kind="tower",
            name=f"{main.path.stem} tower",
            source=str(main.path),
            ignored=tuple(ignored),
            adjustments=tuple(adj),
            source_format="elastodyn",
            **rna,  # type: ignore[arg-type]
        )
    except InputError as exc:
        raise InputError(
            f"ElastoDyn tower file {tf.path}: {_renamed(str(exc), _TOWER_NAMES)}"
        ) from None


def _rna(main: FastFile) -> dict[str, float]:
    """The rotor-nacelle assembly as one rigid mass on the tower top.

    Positions from the tower top (x downwind, y lateral, z up): the yaw bearing at the
    top, the nacelle's mass centre at ``(NacCMxn, NacCMyn, NacCMzn)``, the shaft from
    ``(0, 0, Twr2Shft)`` along ``d = (cos ShftTilt, 0, sin ShftTilt)``, the rotor apex
    ``OverHang`` along it and the hub ``HubCM`` beyond; the blades' mass lies on the
    cone about the apex (``PreCone(1)``). Inertias: the nacelle's about the yaw axis
    (``NacYIner``; its inertia about horizontal axes is not in the file, so it counts as
    a point mass there), the rotor's about the shaft (``HubIner`` plus the blades') and,
    for three or more blades, half of that about any diameter plus the cone's axial
    spread. The tensor is moved to the assembly's mass centre; its products are given
    as BModes' equations take them (:mod:`rotbeam.modes.ends`).
    """
    n_bl = int(main.real("NumBl", default=3.0))
    tilt = math.radians(main.real("ShftTilt", default=0.0))
    d = np.array([math.cos(tilt), 0.0, math.sin(tilt)])
    apex = np.array([0.0, 0.0, main.real("Twr2Shft", default=0.0)])
    apex = apex + main.real("OverHang", default=0.0) * d
    m_bl, s_bl, j_bl = _blade_mass_and_moments(main)
    cone = math.radians(main.real("PreCone(1)", default=0.0))
    hub_mass = main.real("HubMass", default=0.0)
    hub_at = main.real("HubCM", default=0.0)
    rotor_mass = hub_mass + n_bl * m_bl
    # rotor mass centre along the shaft from the apex, and its inertia about it
    axial = (hub_mass * hub_at + n_bl * s_bl * math.sin(cone)) / rotor_mass if rotor_mass else 0.0
    # the generator turns with the rotor through the gearbox: GenIner GBRatio^2 on the
    # low-speed shaft (how the NREL 5MW tower deck's 4.37e7 kg m^2 is made)
    geared = main.real("GenIner", default=0.0) * main.real("GBRatio", default=1.0) ** 2
    j_shaft = main.real("HubIner", default=0.0) + n_bl * j_bl * math.cos(cone) ** 2
    spread = hub_mass * hub_at**2 + n_bl * j_bl * math.sin(cone) ** 2 - rotor_mass * axial**2
    j_diam = 0.5 * j_shaft + spread  # the generator's geared inertia is about the shaft only
    j_shaft += geared
    rotor = j_diam * np.eye(3) + (j_shaft - j_diam) * np.outer(d, d)
    nac = np.array([main.real(f"NacCM{c}n", default=0.0) for c in ("x", "y", "z")])
    nac_mass = main.real("NacMass", default=0.0)
    nac_inertia = np.zeros((3, 3))
    # NacYIner is about the yaw axis (through the tower top): remove the point term the
    # sum below adds about that axis, so it counts once
    nac_inertia[2, 2] = main.real("NacYIner", default=0.0) - nac_mass * (nac[0] ** 2 + nac[1] ** 2)
    parts = [
        (main.real("YawBrMass", default=0.0), np.zeros(3), np.zeros((3, 3))),
        (nac_mass, nac, nac_inertia),
        (rotor_mass, apex + axial * d, rotor),
    ]
    total = sum(m for m, _, _ in parts)
    if total <= 0.0:
        return {}
    cm: np.ndarray = np.sum([m * p for m, p, _ in parts], axis=0) / total
    tensor = np.zeros((3, 3))
    for m, p, own in parts:
        r = p - cm
        tensor += own + m * (np.dot(r, r) * np.eye(3) - np.outer(r, r))
    return {
        "lateral_offset": float(cm[1]),
        "tip_mass": total,
        "tip_offset": float(cm[0]),
        "tip_axial_offset": float(cm[2]),
        "tip_edge_inertia": float(tensor[0, 0]),
        "tip_flap_inertia": float(tensor[1, 1]),
        "tip_torsion_inertia": float(tensor[2, 2]),
        # the products as BModes' equations take them (rotbeam.modes.ends): int x y dm,
        # int y z dm, and the tensor entry -int z x dm
        "tip_flap_edge_product": float(-tensor[0, 1]),
        "tip_torsion_edge_product": float(tensor[2, 0]),
        "tip_flap_torsion_product": float(-tensor[1, 2]),
    }
