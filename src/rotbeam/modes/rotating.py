"""Linear modes of a rotating blade or a tower: frequencies (Hz), labels, shapes.

The stiffness is affine in ``Omega^2``, ``K = K_E + Omega^2 (K_G - K_S)``, so one
assembly (:class:`BladeSolver`) serves every speed.

Modes are labelled by their kinetic-energy shares: the energy carried by
displacement along the section's principal flap and edge directions (turned by twist
+ pitch; a tower's fore-aft and side-side), by the twist and by the stretch, with the
tip mass's. The largest share names the family, counted in ascending frequency:
"1st flap", "1st edge", "2nd flap", "1st torsion", ...
"""

from __future__ import annotations

import math

import numpy as np

from .. import _validate as v
from ..blade.description import Blade, IgnoredInput
from ..errors import InputError
from ..limits import BLADE_RANGES
from ..status import STATICALLY_UNSTABLE
from .fem import (
    BladeMatrices,
    Discretisation,
    ModelOptions,
    assemble,
    element_functions,
    lagrange_functions,
)
from .result import BladeModes, SpanQuadrature, span_quadrature

__all__ = [
    "BLADE_FAMILIES",
    "FAMILIES",
    "TOWER_FAMILIES",
    "BladeModes",
    "BladeSolver",
    "SpanQuadrature",
    "blade_modes",
    "label_modes",
    "ordinal",
    "span_quadrature",
    "unused_inputs",
]

BLADE_FAMILIES = ("flap", "edge", "torsion", "axial")
"""Every family of a blade, in the order of :attr:`BladeModes.participation`'s columns
(torsion and axial present when the model has them; a model with the stretch and not
the twist has ``flap, edge, axial``: :attr:`BladeSolver.families` names the columns)."""
FAMILIES = BLADE_FAMILIES
"""The blade's families (the name the Campbell diagram reads)."""
TOWER_FAMILIES = ("fore-aft", "side-side", "torsion", "axial")
"""Every family of a tower, in the same order."""
DEFAULT_MODES = 6
"""Modes computed when none is asked for (API and CLI)."""
RPM = 2.0 * math.pi / 60.0  # rad/s per rpm
DENSE_MAX = 400
"""Unknowns up to which the dense solver is used (above: sparse shift-invert Lanczos)."""
SHIFT = 1.0
"""Spectral shift (rad^2/s^2) for a stiffness that is only semi-definite (a free root):
``K + SHIFT M`` is positive definite and the rigid-body modes come out at 0."""


def ordinal(n: int) -> str:
    """``1 -> "1st"``, ``2 -> "2nd"``, ``11 -> "11th"``."""
    suffix = "th" if 10 <= n % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(n % 10, "th")
    return f"{n}{suffix}"


def unused_inputs(blade: Blade, model: ModelOptions = ModelOptions()) -> tuple[IgnoredInput, ...]:
    """The blade's ignored inputs plus those the model (with these options) leaves out.

    Parameters
    ----------
    blade : Blade
        The description.
    model : ModelOptions
        The physics kept.

    Returns
    -------
    tuple of IgnoredInput
        Each with what is assumed instead and whether it changes the answer.
    """
    from .fem import resolve

    torsion, axial = resolve(blade, model)
    name = blade.source_name
    extra: list[IgnoredInput] = []

    def add(field: str, value: float, reason: str, warn: bool) -> None:
        extra.append(IgnoredInput(name(field), value, reason, warn))

    def size(field: str) -> float:
        values = getattr(blade, field)
        return 0.0 if values is None else float(np.max(np.abs(values)))

    forced_off = model.torsion is False
    if not torsion:
        if blade.torsion_stiffness is not None:
            why = (
                "" if forced_off else "; it does not couple to bending here (torsion=True adds it)"
            )
            add(
                "torsion_stiffness",
                size("torsion_stiffness"),
                f"sections taken torsionally rigid: no torsion modes{why}",
                False,
            )
        for field in ("mass_centre_offset", "shear_centre_offset"):
            if getattr(blade, field) is not None:
                add(field, size(field), "no effect without the twist of the sections", True)
        for field in (
            "tip_torsion_inertia",
            "tip_torsion_edge_product",
            "tip_flap_torsion_product",
        ):
            if getattr(blade, field):
                add(field, abs(getattr(blade, field)), "no twist degree of freedom", True)
    elif model.twist_axis == "reference" and blade.shear_centre_offset is not None:
        add(
            "shear_centre_offset",
            size("shear_centre_offset"),
            "sections twist about the reference axis (BModes' convention): the shear "
            "centre enters only the tension-centre offset",
            True,
        )
    if not axial:
        if blade.axial_stiffness is not None:
            add(
                "axial_stiffness",
                size("axial_stiffness"),
                "taken inextensible: no axial modes (axial=True adds them)",
                False,
            )
        if blade.tension_centre_offset is not None:
            add("tension_centre_offset", size("tension_centre_offset"), "no stretch", True)
    if not model.rotary_inertia and not torsion:
        for field in ("flap_inertia", "edge_inertia"):
            if getattr(blade, field) is not None:
                add(field, size(field), "no bending rotary inertia and no twist", False)
    if blade.kind == "tower":
        add(
            "gravity",
            0.0,
            "the weight of the tower and its top mass is left out (as BModes does); it "
            "lowers the first bending frequencies slightly",
            False,
        )
    return tuple(blade.ignored) + tuple(extra)


class BladeSolver:
    """One blade (or tower) on one mesh, solved at any rotor speed.

    Parameters
    ----------
    blade : Blade
        The description.
    discretisation : Discretisation
        The mesh. The defaults put the first eight modes of the NREL 5MW and IEA-15
        decks within 5e-6 of a mesh 8x finer (the first ten within 1.1e-5).
    model : ModelOptions
        The physics kept (twist, stretch, rotary inertia, twist axis).
    """

    def __init__(
        self,
        blade: Blade,
        discretisation: Discretisation = Discretisation(),
        model: ModelOptions = ModelOptions(),
    ) -> None:
        self.matrices = mat = assemble(blade, discretisation, model)
        self._ignored = unused_inputs(blade, model)
        bending = (TOWER_FAMILIES if blade.kind == "tower" else BLADE_FAMILIES)[:2]
        self.families: tuple[str, ...] = (
            bending + ("torsion",) * mat.torsion + ("axial",) * mat.axial
        )
        # shares use the kinetic energy at the Gauss points, and the tip mass's: each
        # field at the points is a fixed linear map of the free unknowns
        q = span_quadrature(mat.nodes, 4)
        self._quad = q
        le = np.diff(mat.nodes)[q.element]
        h = element_functions(le, q.xi[:, None])[0][:, 0, :]  # (point, 4)
        lag = lagrange_functions(le, q.xi[:, None])[0][:, 0, :]  # (point, 4)
        theta = np.radians(blade.at(q.zeta, "twist") + blade.pitch)
        c, s = np.cos(theta), np.sin(theta)
        layout, e = mat.layout, q.element
        where = np.full(layout.size, -1)
        where[mat.free] = np.arange(mat.size)

        def field(columns: list[tuple[np.ndarray, np.ndarray]]):  # noqa: ANN202 (sparse)
            """``(point, free dof)`` sparse map: shape-function values at their unknowns."""
            rows, cols, vals = [], [], []
            for idx, values in columns:
                j = where[idx]
                ok = j >= 0
                rows.append(np.flatnonzero(ok))
                cols.append(j[ok])
                vals.append(values[ok])
            import scipy.sparse  # on use, as scipy.linalg

            shape = (q.zeta.size, mat.size)
            triplets = (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols)))
            return scipy.sparse.csr_matrix(triplets, shape=shape)  # duplicates summed

        def hermite(name: str) -> list[tuple[np.ndarray, np.ndarray]]:
            idx = layout.index(name)
            return [
                (idx[e, 0], h[:, 0]),
                (idx[e, 1], h[:, 1]),
                (idx[e + 1, 0], h[:, 2]),
                (idx[e + 1, 1], h[:, 3]),
            ]

        w, vv = hermite("w"), hermite("v")
        maps = {
            "flap": field([(i, c * x) for i, x in w] + [(i, s * x) for i, x in vv]),
            "edge": field([(i, c * x) for i, x in vv] + [(i, -s * x) for i, x in w]),
        }
        for name, present in (("phi", mat.torsion), ("u", mat.axial)):
            if present:
                nodal, mid = layout.index(name), layout.index(f"{name}_mid")
                cols = (nodal[e], mid[e, 0], mid[e, 1], nodal[e + 1])
                maps[name] = field([(idx, lag[:, k]) for k, idx in enumerate(cols)])
        self._maps = maps
        self._mw = blade.at(q.zeta, "mass_per_length") * q.weights * blade.length
        jf, je, _ = blade.section_inertias()
        self._jw = np.interp(q.zeta, blade.span, jf + je) * q.weights * blade.length
        tt = math.radians(blade.twist[-1] + blade.pitch)
        self._tip_cs = (math.cos(tt), math.sin(tt))

    @property
    def blade(self) -> Blade:
        return self.matrices.blade

    def _sparse(self, rpm: float):  # noqa: ANN202 (scipy.sparse matrix)
        """``K(Omega)`` as a sparse matrix (the band of the assembled matrices)."""
        mat = self.matrices
        k = mat.sparse("stiffness")
        omega = rpm * RPM
        if not omega:
            return k
        return k + (omega * omega) * (mat.sparse("geometric") - mat.sparse("softening"))

    def stiffness(self, rpm: float) -> np.ndarray:
        """``K(Omega) = K_E + Omega^2 (K_G - K_S)`` on the free dofs.

        Parameters
        ----------
        rpm : float
            Rotor speed (rpm); 0 for a tower.

        Returns
        -------
        ndarray
            The stiffness matrix.
        """
        omega = v.in_range("rpm", rpm, BLADE_RANGES["rotor_speed"]) * RPM
        if omega and self.blade.kind == "tower":
            raise InputError(f"rpm: a tower does not rotate, got {rpm:g}")
        mat = self.matrices
        if not omega:
            return mat.stiffness
        return mat.stiffness + (omega * omega) * (mat.geometric - mat.softening)

    def eigen(self, rpm: float, n_modes: int) -> tuple[np.ndarray, np.ndarray]:
        """``omega^2`` (ascending) and M-orthonormal free-dof vectors ``(mode, dof)``.

        Parameters
        ----------
        rpm : float
            Rotor speed (rpm).
        n_modes : int
            Lowest modes to compute.

        Returns
        -------
        omega2 : ndarray
            ``(n_modes,)`` squared circular frequencies (rad^2/s^2).
        vectors : ndarray
            ``(n_modes, dof)`` mass-normalised eigenvectors.

        Notes
        -----
        Solved as ``M x = mu K x`` for the largest ``mu = 1/omega^2``: the low modes
        are then the well-conditioned end of the spectrum (solving ``K x = omega^2 M x``
        directly loses them to round-off on fine meshes of blades whose stiffness
        spans five decades). A root that is not clamped may have rigid-body modes
        (``omega = 0``: a free or pinned root), so its stiffness, only semi-definite,
        is shifted by :data:`SHIFT`; one that is
        indefinite (statically unstable) falls back to the direct form, which resolves
        the negative roots. Above :data:`DENSE_MAX` unknowns the banded matrices are
        solved by shift-invert Lanczos about ``omega^2 = 0`` (a sparse factorisation of
        ``K``), five times faster than the dense solver on a coupled blade of 600
        unknowns and as accurate (1e-10).
        """
        import scipy.linalg  # on use: keeps the CLI's start-up light

        mat = self.matrices
        n = v.integer("modes", n_modes, minimum=1, maximum=mat.size)
        clamped = self.blade.root == "clamped"
        if mat.size > DENSE_MAX and n < mat.size // 4:
            self.stiffness(rpm)  # validates the speed
            shift = 0.0 if clamped else -SHIFT
            found = _banded_eigen(self._sparse(rpm), mat.sparse("mass"), n, shift)
            if found is not None:
                lam, x = found
                if not clamped:
                    lam[np.abs(lam) <= 1e-7 * SHIFT] = 0.0  # round-off of a rigid-body mode
                x = x / np.sqrt(np.sum(x * (mat.mass @ x), axis=0))
                return lam, x.T
        k = self.stiffness(rpm)
        top = [mat.size - n, mat.size - 1]
        try:
            if not clamped:  # rigid-body modes possible: K only semi-definite
                raise np.linalg.LinAlgError
            mu, x = scipy.linalg.eigh(mat.mass, k, subset_by_index=top)
            lam, x = 1.0 / mu[::-1], x[:, ::-1]
        except np.linalg.LinAlgError:
            try:
                mu, x = scipy.linalg.eigh(mat.mass, k + SHIFT * mat.mass, subset_by_index=top)
                lam, x = 1.0 / mu[::-1] - SHIFT, x[:, ::-1]
                lam[np.abs(lam) <= 1e-7 * SHIFT] = 0.0  # round-off of a rigid-body mode
            except np.linalg.LinAlgError:
                lam, x = scipy.linalg.eigh(k, mat.mass, subset_by_index=[0, n - 1])
        x = x / np.sqrt(np.sum(x * (mat.mass @ x), axis=0))
        return lam, x.T

    def _fields(self, vectors: np.ndarray) -> dict[str, np.ndarray]:
        """Principal flap and edge displacements, twist and stretch ``(mode, point)``."""
        flat = np.atleast_2d(vectors)
        return {name: (m @ flat.T).T for name, m in self._maps.items()}

    def participation(self, vectors: np.ndarray) -> np.ndarray:
        """Kinetic-energy shares of the families (:attr:`families`, in that order).

        Parameters
        ----------
        vectors : ndarray
            ``(mode, dof)`` free-dof vectors.

        Returns
        -------
        ndarray
            ``(mode, family)`` shares, each row summing to 1: ``int m u_f^2`` (flap),
            ``int m u_e^2`` (edge), ``int J_p phi^2`` (torsion), ``int m u^2`` (axial),
            each with the tip mass's part.
        """
        f = self._fields(vectors)
        parts = [f["flap"] ** 2 @ self._mw, f["edge"] ** 2 @ self._mw]
        blade, mat = self.blade, self.matrices
        tip = mat.full_vector(vectors)[:, -1, :]
        c, s = self._tip_cs
        flap_t, edge_t = tip[:, 0] * c + tip[:, 2] * s, tip[:, 2] * c - tip[:, 0] * s
        parts[0] = parts[0] + blade.tip_mass * flap_t**2
        parts[1] = parts[1] + blade.tip_mass * edge_t**2
        if mat.torsion:
            phi_t = mat.component(vectors, "phi")[:, -1]
            parts.append(f["phi"] ** 2 @ self._jw + blade.tip_torsion_inertia * phi_t**2)
        if mat.axial:
            u_t = mat.component(vectors, "u")[:, -1]
            parts.append(f["u"] ** 2 @ self._mw + blade.tip_mass * u_t**2)
        energy = np.stack(parts, axis=1)
        total = np.sum(energy, axis=1, keepdims=True)
        return energy / np.where(total > 0.0, total, 1.0)

    def _split_degenerate(self, lam: np.ndarray, x: np.ndarray) -> np.ndarray:
        """Within a cluster of equal eigenvalues (an untwisted blade with equal flap and
        edge stiffness at rest), pick the basis that separates flap from edge."""
        tol = 1e-9 * max(float(np.max(np.abs(lam))), 1e-300)
        x = x.copy()
        i = 0
        while i < lam.size:  # each pass moves i past one cluster: at most lam.size passes
            j = i + 1
            while j < lam.size and abs(lam[j] - lam[i]) <= tol:
                j += 1
            if j - i > 1:
                uf = self._fields(x[i:j])["flap"]
                form = (uf * self._mw) @ uf.T  # flap kinetic energy, bilinear
                _, rot = np.linalg.eigh(form)
                x[i:j] = rot[:, ::-1].T @ x[i:j]  # flap-most first
            i = j
        return x

    def modes(self, rpm: float, n_modes: int = DEFAULT_MODES) -> BladeModes:
        """The lowest ``n_modes`` modes at ``rpm``, labelled and tip-normalised.

        Parameters
        ----------
        rpm : float
            Rotor speed (rpm), >= 0 (0 for a tower).
        n_modes : int
            Modes to return (ascending frequency).

        Returns
        -------
        BladeModes
            Frequencies, shapes, labels and a status.
        """
        lam, x = self.eigen(rpm, n_modes)
        x = self._split_degenerate(lam, x)
        part = self.participation(x)
        x = _tip_normalised(self.matrices, x, part, self.families)
        labels = label_modes(part, self.families)
        unstable = np.flatnonzero(lam < 0.0)
        status, message = "ok", ""
        if unstable.size:
            status = STATICALLY_UNSTABLE
            message = (
                f"{labels[unstable[0]]} has omega^2 = {lam[unstable[0]]:.4g} rad^2/s^2 < 0 "
                f"at {rpm:g} rpm: the straight beam buckles under the in-plane softening"
            )
        return BladeModes(
            float(rpm),
            lam,
            x,
            part,
            labels,
            self.matrices,
            self._ignored,
            status,
            message,
            self.families,
        )


def _banded_eigen(k, m, n: int, sigma: float) -> tuple[np.ndarray, np.ndarray] | None:  # noqa: ANN001
    """The ``n`` eigenpairs of ``K x = omega^2 M x`` nearest ``sigma`` (ascending), by
    shift-invert Lanczos on the sparse (banded) ``k`` and ``m``; ``None`` if it fails."""
    import scipy.sparse.linalg

    try:
        lam, x = scipy.sparse.linalg.eigsh(
            k, k=n, M=m, sigma=sigma, which="LM", tol=1e-13, v0=np.ones(k.shape[0])
        )
    except (RuntimeError, scipy.sparse.linalg.ArpackError):
        return None
    order = np.argsort(lam)
    return lam[order], x[:, order]


def _tip_normalised(
    mat: BladeMatrices, x: np.ndarray, part: np.ndarray, families: tuple[str, ...]
) -> np.ndarray:
    """Bending modes to unit tip deflection, torsion modes to unit tip twist, axial modes
    to unit tip stretch (the largest value along the span where the tip does not move)."""
    bend = mat.full_vector(x)  # (mode, node, 4)
    size = np.hypot(bend[:, :, 0], bend[:, :, 2])
    dominant = np.where(
        np.abs(bend[:, :, 0]) >= np.abs(bend[:, :, 2]), bend[:, :, 0], bend[:, :, 2]
    )
    family = np.argmax(part, axis=1)
    for k, name in enumerate(families[2:], start=2):
        values = mat.component(x, "phi" if name == "torsion" else "u")
        pick = family == k
        size[pick] = np.abs(values[pick])
        dominant[pick] = values[pick]
    tip = size[:, -1]
    # where the tip stays put (a pinned or free end is not a tip), the largest node
    node = np.where(tip > 1e-9 * np.max(size, axis=1), size.shape[1] - 1, np.argmax(size, axis=1))
    rows = np.arange(x.shape[0])
    amp, sign = size[rows, node], np.sign(dominant[rows, node])
    scale = np.where(amp > 0, np.where(sign == 0, 1.0, sign) / np.where(amp > 0, amp, 1.0), 1.0)
    return x * scale[:, None]


def label_modes(
    participation: np.ndarray, families: tuple[str, ...] | None = None
) -> tuple[str, ...]:
    """ "1st flap", "1st edge", "1st torsion", ... from energy shares, counted in row order.

    Parameters
    ----------
    participation : ndarray
        ``(mode, family)`` shares.
    families : tuple of str or None
        The column names; ``None``: the blade's (:data:`BLADE_FAMILIES`, as many as
        there are columns).

    Returns
    -------
    tuple of str
        One label per row.
    """
    names = BLADE_FAMILIES[: participation.shape[1]] if families is None else families
    counts = dict.fromkeys(names, 0)
    labels = []
    for row in participation:
        family = names[int(np.argmax(row))]
        counts[family] += 1
        labels.append(f"{ordinal(counts[family])} {family}")
    return tuple(labels)


def blade_modes(
    blade: Blade,
    rpm: float | None = None,
    *,
    n_modes: int = DEFAULT_MODES,
    discretisation: Discretisation = Discretisation(),
    model: ModelOptions = ModelOptions(),
) -> BladeModes:
    """Linear modes of ``blade`` (or a tower) at a held rotor speed.

    Parameters
    ----------
    blade : Blade
        The description.
    rpm : float or None
        Rotor speed (rpm), >= 0; ``None`` takes the blade file's own speed (0 if none,
        and always for a tower).
    n_modes : int
        Modes to return (ascending frequency).
    discretisation : Discretisation
        Finite-element mesh.
    model : ModelOptions
        The physics kept (twist, stretch, rotary inertia, twist axis).

    Returns
    -------
    BladeModes
        Frequencies (Hz), shapes and labels of the lowest ``n_modes`` modes.

    Examples
    --------
    >>> from rotbeam import TABLE2
    >>> m = blade_modes(TABLE2, 0.0, n_modes=2)
    >>> m.labels
    ('1st flap', '1st edge')
    """
    if rpm is None:
        rpm = 0.0 if blade.kind == "tower" else (blade.rotor_speed or 0.0)
    return BladeSolver(blade, discretisation, model).modes(rpm, n_modes)
