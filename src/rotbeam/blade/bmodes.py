"""BModes input: the main file (``.bmi``) and the section-properties file it names.

Read **by position, as BModes v3.00 reads them** (``BModes.f90``): each line is
consumed in order, a value is the first item of its line and the text after it is a
label for humans. A label that names a different input than its position is warned
about (the deck is shifted); the rotor speed labelled ``romg``, as in NREL's own
certification decks, is the same input. The section file's columns are taken in
BModes' fixed order (``sec_loc str_tw tw_iner mass_den flp_iner edge_iner flp_stff
edge_stff tor_stff axial_stff cg_offst sc_offst tc_offst``), whatever its header says;
a header that names them in another order is warned about.

A tower deck (``beam_type`` 2) adds the support block after the mesh, in both dialects
in use: BModes v3.00's (``tow_support`` 1 tension wires, 2 a platform) and the later
one in which ``tow_support`` 1 is a platform followed by the wires (told apart, as the
later BModes does, by whether a number follows). As BModes does for a tower, the
twist and the offsets are set to zero and the side-side stiffness and inertia to the
fore-aft ones (each listed when the file gave something else).

``radius`` is the tip radius along the blade axis (a tower's height above the ground
or the sea); ``hub_rad`` the root radius (a tower's rigid base height); stations
``sec_loc`` are ``r/L`` from the root.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import InputError
from .description import Blade
from .fields import HUB_CONN, SOURCE_NAMES, Adjustment, IgnoredInput
from .records import RecordReader
from .support import Platform, SpanTable, TowerSupport, Wires

__all__ = ["COLUMNS", "read_bmodes"]

COLUMNS = (
    "sec_loc str_tw tw_iner mass_den flp_iner edge_iner flp_stff edge_stff tor_stff "
    "axial_stff cg_offst sc_offst tc_offst"
).split()
"""The section-file columns in the order BModes reads them."""

_MULTIPLIERS = {
    "sec_mass_mult": "mass_den (not the section inertias, as in BModes)",
    "flp_iner_mult": "flp_iner",
    "lag_iner_mult": "edge_iner",
    "flp_stff_mult": "flp_stff",
    "edge_stff_mult": "edge_stff",
    "tor_stff_mult": "tor_stff",
    "axial_stff_mult": "axial_stff",
    "cg_offst_mult": "cg_offst",
    "sc_offst_mult": "sc_offst",
    "tc_offst_mult": "tc_offst",
}
_SYNONYMS: dict[str, tuple[str, ...]] = {
    "rot_rpm": ("romg",),
    "rpm_mult": ("romg_mult",),
    "hub_rad": ("rroot",),
    "precone": ("btp",),
}
_KNOWN = (
    "echo beam_type rot_rpm romg rpm_mult romg_mult radius hub_rad precone bl_thp hub_conn "
    "modepr tabdelim mid_node_tw tip_mass cm_loc cm_axial ixx_tip iyy_tip izz_tip ixy_tip "
    "izx_tip iyz_tip id_mat sec_props_file nselt tow_support draft cm_pform mass_pform "
    "ref_msl n_secs_m_distr z_distr_m distr_m n_secs_k_distr z_distr_k distr_k "
    "n_attachments n_wires node_attach wire_stfness th_wire n_secs"
).split() + list(_MULTIPLIERS)


def _main(path: Path) -> tuple[dict, RecordReader]:
    """Every main-file entry, read in BModes' order."""
    r = RecordReader(path, "BModes file", synonyms=_SYNONYMS, known=_KNOWN)
    d: dict = {}
    r.comment("header")
    d["title"] = r.comment("title").strip()
    r.comment("blank")
    r.comment("general parameters header")
    d["echo"] = r.flag("Echo")
    d["beam_type"] = r.integer("beam_type")
    d["line_beam_type"] = r.next
    for key in ("rot_rpm", "rpm_mult", "radius", "hub_rad", "precone", "bl_thp"):
        d[key] = r.real(key)
        d[f"line_{key}"] = r.next
    d["hub_conn"] = r.integer("hub_conn")
    d["line_hub_conn"] = r.next
    d["modepr"] = r.integer("modepr")
    r.flag("TabDelim")
    r.flag("mid_node_tw")
    r.comment("blank")
    r.comment("tip mass header")
    for key in ("tip_mass", "cm_loc", "cm_axial", "ixx_tip", "iyy_tip", "izz_tip"):
        d[key] = r.real(key)
    for key in ("ixy_tip", "izx_tip", "iyz_tip"):
        d[key] = r.real(key)
    r.comment("blank")
    r.comment("distributed-property header")
    d["id_mat"] = r.integer("id_mat")
    d["line_id_mat"] = r.next
    d["sec_props_file"] = r.text("sec_props_file")
    r.comment("blank")
    r.comment("scaling factors header")
    for key in _MULTIPLIERS:
        d[key] = r.real(key)
    r.comment("blank")
    r.comment("discretisation header")
    d["nselt"] = r.integer("nselt")
    if d["nselt"] < 1:
        raise r.fail("nselt", f"must be >= 1, got {d['nselt']}")
    r.comment("el_loc header")
    d["el_loc"] = np.array(r.reals("el_loc", d["nselt"] + 1))
    if d["beam_type"] == 2:
        d["support"] = _support(r, d)
    return d, r


def _support(r: RecordReader, d: dict) -> dict:
    """The tower-support block (after the mesh) in either dialect."""
    r.comment("blank")
    r.comment("tower support header")
    code = r.integer("tow_support")
    if code not in (0, 1, 2):
        raise r.fail("tow_support", f"must be 0, 1 or 2, got {code}")
    out: dict = {"code": code}
    platform = code == 2 or (code == 1 and _is_number(r.peek()))
    if platform:
        out["draft"] = r.real("draft")
        out["cm_pform"] = r.real("cm_pform")
        out["mass_pform"] = r.real("mass_pform")
        r.comment("platform inertia header")
        out["i_matrix"] = np.array([r.reals("i_matrix_pform", 3) for _ in range(3)])
        out["ref_msl"] = r.real("ref_msl")
        for key in ("hydro_M", "hydro_K", "mooring_K"):
            r.comment(f"{key} header")
            out[key] = np.array([r.reals(key, 6) for _ in range(6)])
        for key, what in (("m", "added mass"), ("k", "stiffness")):
            r.comment("blank")
            r.comment(f"distributed {what} header")
            n = r.integer(f"n_secs_{key}_distr")
            if n < 0:
                raise r.fail(f"n_secs_{key}_distr", f"must be >= 0, got {n}")
            out[f"z_{key}"] = np.array(r.reals(f"z_distr_{key}", n))
            out[f"distr_{key}"] = np.array(r.reals(f"distr_{key}", n))
        if code == 1:  # the later dialect: wires follow the platform
            r.comment("blank")
            out["wires"] = _wires(r)
    elif code == 1:
        out["wires"] = _wires(r)
    return out


def _wires(r: RecordReader) -> dict:
    r.comment("tension wires header")
    n = r.integer("n_attachments")
    if n < 0:
        raise r.fail("n_attachments", f"must be >= 0, got {n}")
    return {
        "n_wires": r.integers("n_wires", n),
        "node_attach": r.integers("node_attach", n),
        "wire_stfness": r.reals("wire_stfness", n),
        "th_wire": r.reals("th_wire", n),
        "line": r.next,
    }


def _is_number(text: str | None) -> bool:
    try:
        float(str(text).replace("d", "e").replace("D", "e"))
    except ValueError:
        return False
    return True


def _sections(path: Path, names_line_warns: list[str]) -> tuple[dict[str, np.ndarray], str]:
    """The section table by BModes' column order; returns the columns and the title."""
    r = RecordReader(path, "BModes section file", known=("n_secs",))
    title = r.comment("title").strip()
    n = r.integer("n_secs")
    if n < 2:
        raise r.fail("n_secs", f"must be >= 2, got {n}")
    r.comment("blank")
    header = r.comment("column titles").split()
    r.comment("column units")
    if header and header != COLUMNS[: len(header)]:
        text = (
            f"{r.where(r.next - 1)}: columns are read in BModes' order "
            f"({' '.join(COLUMNS)}), but the header reads {' '.join(header)}"
        )
        names_line_warns.append(text)
    rows = []
    for _ in range(n):
        start = r.next
        try:
            rows.append(r.reals("section row", len(COLUMNS)))
        except InputError as exc:
            text = str(exc)
            if "the file ends" in text:
                raise InputError(
                    f"BModes section file {path}: n_secs = {n} but only {len(rows)} rows follow"
                ) from None
            raise
        # a row split over lines is legal Fortran, a short row usually a broken table
        if r.next - start > 1 and len(r.lines[start].split()) < len(COLUMNS):
            line = start + 1
            got = len(r.lines[start].split())
            raise InputError(
                f"BModes section file {path} line {line}: expected {len(COLUMNS)} values, got {got}"
            )
    table = np.array(rows)
    return {name: table[:, i] for i, name in enumerate(COLUMNS)}, title


def read_bmodes(path: str | Path) -> Blade:
    """Read a BModes blade or tower: main file ``path`` and its section-properties file.

    The property multipliers are applied (and listed as adjustments). Inputs rotbeam
    does not use are listed in :attr:`Blade.ignored` with their effect; the
    finite-element mesh (``nselt``, ``el_loc``) is not an input of the beam (rotbeam
    chooses its own), except that a tower's wires are attached at its nodes.

    Parameters
    ----------
    path : str or Path
        The ``.bmi`` main file.

    Returns
    -------
    Blade
        ``kind="blade"`` for ``beam_type`` 1, ``"tower"`` (with its support) for 2.

    Raises
    ------
    InputError
        A missing or unreadable entry, a value out of range or a broken section table;
        the message names the file and the line.
    """
    import logging

    path = Path(path)
    d, reader = _main(path)
    where = f"BModes file {path}"
    if d["beam_type"] not in (1, 2):
        raise reader.fail(
            "beam_type",
            f"must be 1 (blade) or 2 (tower), got {d['beam_type']}",
            d["line_beam_type"],
        )
    if d["hub_conn"] not in HUB_CONN:
        raise reader.fail(
            "hub_conn",
            "must be 1 (clamped), 2 (free), 3 (axial and torsion fixed) or 4 (pinned), "
            f"got {d['hub_conn']}",
            d["line_hub_conn"],
        )
    if d["id_mat"] != 1:
        raise reader.fail("id_mat", f"must be 1 (isotropic), got {d['id_mat']}", d["line_id_mat"])
    for key in ("rot_rpm", "rpm_mult", "radius", "hub_rad"):
        if d[key] < 0.0:
            raise reader.fail(key, f"must be >= 0, got {d[key]:g}", d[f"line_{key}"])
    name = d["sec_props_file"].replace("\\", "/")
    section_path = path.parent / name
    warnings: list[str] = []
    t, _ = _sections(section_path, warnings)
    for text in warnings:
        logging.getLogger(__name__).warning("%s", text)
    tower = d["beam_type"] == 2
    m = {key: d[key] for key in _MULTIPLIERS}
    adjustments = tuple(
        Adjustment(key, m[key], True, f"multiplies {what}") for key, what in _MULTIPLIERS.items()
    )
    ignored: list[IgnoredInput] = []
    draft = d["support"].get("draft", 0.0) if tower else 0.0
    length = d["radius"] + draft - d["hub_rad"]
    if length <= 0.0:
        what = "tower height + draft" if tower else "the tip radius"
        raise reader.fail(
            "radius",
            f"{what} must exceed hub_rad ({d['hub_rad']:g} m), got {d['radius'] + draft:g}",
            d["line_radius"],
        )
    # BModes divides the inertias by the mass density and multiplies the density back:
    # sec_mass_mult scales the mass, flp_iner_mult and lag_iner_mult the inertias
    sections = {
        "span": t["sec_loc"],
        "mass_per_length": t["mass_den"] * m["sec_mass_mult"],
        "flap_stiffness": t["flp_stff"] * m["flp_stff_mult"],
        "edge_stiffness": t["edge_stff"] * m["edge_stff_mult"],
        "twist": t["str_tw"],
        "torsion_stiffness": t["tor_stff"] * m["tor_stff_mult"],
        "axial_stiffness": t["axial_stff"] * m["axial_stff_mult"],
        "flap_inertia": t["flp_iner"] * m["flp_iner_mult"],
        "edge_inertia": t["edge_iner"] * m["lag_iner_mult"],
        "inertia_twist": t["tw_iner"],
        "mass_centre_offset": t["cg_offst"] * m["cg_offst_mult"],
        "shear_centre_offset": t["sc_offst"] * m["sc_offst_mult"],
        "tension_centre_offset": t["tc_offst"] * m["tc_offst_mult"],
    }
    stand_in = _inextensible_stand_in(sections, length)
    if stand_in is not None:
        ignored.append(stand_in)
        sections["axial_stiffness"] = None
    kwargs: dict = {}
    if tower:
        ignored += _tower_overrides(sections, d)
        kwargs["support"] = _tower_support(d, length, reader)
        kwargs["kind"] = "tower"
    else:
        kwargs.update(
            precone=d["precone"],
            pitch=d["bl_thp"],
            rotor_speed=d["rot_rpm"] * d["rpm_mult"],
        )
    try:
        return Blade(
            length=length,
            hub_radius=d["hub_rad"],
            tip_mass=d["tip_mass"],
            tip_offset=d["cm_loc"],
            tip_axial_offset=d["cm_axial"],
            tip_edge_inertia=d["ixx_tip"],
            tip_flap_inertia=d["iyy_tip"],
            tip_torsion_inertia=d["izz_tip"],
            tip_flap_edge_product=d["ixy_tip"],
            tip_torsion_edge_product=d["izx_tip"],
            tip_flap_torsion_product=d["iyz_tip"],
            root=HUB_CONN[d["hub_conn"]],
            name=path.stem,
            source=str(path),
            ignored=tuple(ignored),
            adjustments=adjustments,
            source_format="bmodes",
            **sections,
            **kwargs,
        )
    except InputError as exc:
        raise InputError(f"{where}: {_bmodes_name(str(exc))}") from None


def _bmodes_name(message: str) -> str:
    """Rename rotbeam's field in a validation message to the BModes input name."""
    head, sep, rest = message.partition(":")
    base, bracket, index = head.partition("[")
    names = SOURCE_NAMES["bmodes"]
    if base in names:
        return f"{names[base]}{bracket}{index}{sep}{rest}"
    return message


STAND_IN = 1e6
"""``EA L^2 / EI`` above which a deck's axial stiffness stands for "inextensible": real
blades and towers lie near 1e3 to 1e4 (the certification decks: 1.2e3 to 1.7e4); decks
written by tools that fill the column with ``1e6 EI`` lie near 1e9 to 1e10."""


def _inextensible_stand_in(sections: dict, length: float) -> IgnoredInput | None:
    """An ``axial_stff`` column that only says "inextensible", listed instead of used (a
    tension-centre offset couples stretch to bending, so then it is always used)."""
    ea = sections["axial_stiffness"]
    ei = np.maximum(sections["flap_stiffness"], sections["edge_stiffness"])
    if np.any(sections["tension_centre_offset"]) or not np.all(ea * length**2 / ei > STAND_IN):
        return None
    return IgnoredInput(
        "axial_stff",
        float(np.max(ea)),
        f"a stand-in for an inextensible beam (EA L^2 / EI > {STAND_IN:g} at every "
        "station): taken inextensible",
        warn=False,
    )


def _tower_overrides(sections: dict[str, np.ndarray], d: dict) -> list[IgnoredInput]:
    """BModes' tower rules: no twist or offsets, side-side = fore-aft (listed if not so)."""
    out = []
    zero = np.zeros_like(sections["span"])
    for key, bmodes in (
        ("twist", "str_tw"),
        ("inertia_twist", "tw_iner"),
        ("mass_centre_offset", "cg_offst"),
        ("shear_centre_offset", "sc_offst"),
        ("tension_centre_offset", "tc_offst"),
    ):
        size = float(np.max(np.abs(sections[key])))
        if size:
            out.append(IgnoredInput(bmodes, size, "BModes sets it to zero for a tower"))
        sections[key] = zero
    for key, fa, bmodes in (
        ("edge_stiffness", "flap_stiffness", "edge_stff"),
        ("edge_inertia", "flap_inertia", "edge_iner"),
    ):
        diff = float(np.max(np.abs(sections[key] - sections[fa])))
        if diff:
            out.append(
                IgnoredInput(
                    bmodes,
                    diff,
                    "BModes sets a tower's side-side value equal to its fore-aft one "
                    "(max |difference| given)",
                )
            )
        sections[key] = sections[fa]
    for key, unit in (("rot_rpm", "rpm"), ("precone", "deg"), ("bl_thp", "deg")):
        if d[key]:
            out.append(
                IgnoredInput(key, abs(d[key]), f"a tower does not rotate ({unit}); set to 0")
            )
    return out


def _tower_support(d: dict, length: float, reader: RecordReader) -> TowerSupport | None:
    s = d["support"]
    wires: tuple[Wires, ...] = ()
    if "wires" in s:
        w = s["wires"]
        nodes = d["el_loc"] * length
        found = []
        for k, node in enumerate(w["node_attach"]):
            if not 2 <= node <= d["nselt"] + 1:
                raise reader.fail(
                    "node_attach",
                    f"must be a mesh node 2..{d['nselt'] + 1} (el_loc), got {node}",
                    w["line"],
                )
            if w["wire_stfness"][k] == 0.0:
                continue
            try:
                found.append(
                    Wires(
                        height=float(nodes[node - 1]),
                        count=w["n_wires"][k],
                        stiffness=w["wire_stfness"][k],
                        angle=w["th_wire"][k],
                    )
                )
            except InputError as exc:
                raise InputError(f"{reader.where(w['line'])}: {exc}") from None
        wires = tuple(found)
    platform = springs = added = None
    if "draft" in s:
        base = -s["draft"] + d["hub_rad"]  # height of the flexible base above the sea
        mass = np.zeros((6, 6))
        mass[:3, :3] = np.eye(3) * s["mass_pform"]
        mass[3:, 3:] = s["i_matrix"]
        matrices = (s["hydro_M"], s["hydro_K"], s["mooring_K"])
        if s["mass_pform"] or np.any(s["i_matrix"]) or any(np.any(a) for a in matrices):
            platform = Platform(
                mass=mass,
                mass_height=-s["cm_pform"] - base,
                added_mass=s["hydro_M"],
                hydrostatic=s["hydro_K"],
                mooring=s["mooring_K"],
                reference_height=-s["ref_msl"] - base,
            )
        try:
            if s["z_k"].size and np.any(s["distr_k"]):
                springs = SpanTable(s["z_k"], s["distr_k"])
            if s["z_m"].size and np.any(s["distr_m"]):
                added = SpanTable(s["z_m"], s["distr_m"])
        except InputError as exc:
            raise InputError(f"BModes file {reader.path}: {exc}") from None
    if not wires and platform is None and springs is None and added is None:
        return None
    return TowerSupport(wires=wires, platform=platform, springs=springs, added_mass=added)
