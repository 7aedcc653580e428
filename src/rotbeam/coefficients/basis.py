r"""A blade's own modes as the shortening models' basis, and its coefficients.

:class:`BladeBasis` is a coefficient source (:class:`rotbeam.models.single.CoefficientSource`):
the blade's linear modes at a held rotor speed (:mod:`rotbeam.modes.rotating`) and the
tensors of :func:`rotbeam.coefficients.tensors.modal_tensors` over them, weighted by the
blade's own mass and stiffness. With the modes at the held speed, PM's and KM's
single-mode linear frequency is the blade's own (Campbell) frequency. For a uniform blade
and the closed-form cantilever basis every entry equals :func:`rotbeam.mode_coefficients`
(``tests/test_blade_coefficients.py``, to 1e-10).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

from .. import _validate as v
from ..blade.description import Blade
from ..errors import InputError
from ..modes.basis import ModeShapes, mode_shapes
from ..modes.fem import Discretisation
from ..modes.rotating import DEFAULT_MODES, BladeModes, blade_modes
from .betas import Coefficients, diagonal
from .tensors import LazyTensors, modal_tensors

__all__ = ["BladeBasis", "blade_basis"]


@dataclass(frozen=True, eq=False)
class BladeBasis:
    """The modal basis of one blade and its shortening-model coefficients.

    A coefficient source (:class:`rotbeam.models.single.CoefficientSource`) for
    :func:`rotbeam.hub_beam_model` and :func:`rotbeam.models.nmode.multimode_model`:
    ``coefficients(i)`` gives mode ``i``'s betas, ``tensors(n)`` the N-mode tensors,
    ``reference_beam`` the reference beam whose ``m_b L^2``, ``EI_ref / (m_bar L^4)`` and
    ``R_H / L`` the betas are made with.

    Parameters
    ----------
    blade : Blade
        The description.
    shapes : ModeShapes
        The modal basis.
    modes : BladeModes or None
        The finite-element modes (``None`` for a closed-form basis).
    hub_inertia : float
        ``I_H`` (kg m^2) in ``beta_1`` (held-speed results do not depend on it).
    """

    blade: Blade
    shapes: ModeShapes
    modes: BladeModes | None = None
    hub_inertia: float = 0.0

    @property
    def labels(self) -> tuple[str, ...]:
        return self.shapes.labels

    @property
    def rpm(self) -> float:
        return self.shapes.rpm

    def index(self, mode: int | str) -> int:
        """1-based index of a basis mode.

        Parameters
        ----------
        mode : int or str
            A label ("1st edge", as ``rotbeam campbell`` prints it) or a number.

        Returns
        -------
        int
            The index, 1-based.
        """
        if isinstance(mode, str):
            text = mode.strip()
            if text.isdigit():
                mode = int(text)
            else:
                for i, label in enumerate(self.labels):
                    if label.lower() == " ".join(text.lower().split()):
                        return i + 1
                raise InputError(
                    f"mode: must be one of {', '.join(repr(x) for x in self.labels)} "
                    f"or 1..{len(self.labels)}, got {text!r}"
                )
        return v.integer("mode", mode, minimum=1, maximum=len(self.labels))

    def family(self, mode: int | str) -> str:
        """The family that names a basis mode.

        Parameters
        ----------
        mode : int or str
            Label or 1-based number.

        Returns
        -------
        str
            ``"flap"`` or ``"edge"``.
        """
        return self.labels[self.index(mode) - 1].split()[-1]

    @property
    def reference_stiffness(self) -> float:
        """``EI_ref`` (N m^2): the blade's reference-beam stiffness, the span mean of the
        edgewise stiffness (the paper's bending direction); only the products
        ``beta^2 beta_5``, ``beta^2 beta_6`` are physical."""
        return self.blade.flexural_rigidity

    @property
    def reference_beam(self) -> Blade:
        """The reference uniform beam: the blade's ``L``, ``m_b``, ``R_H``, ``EI_ref`` and the
        basis' hub inertia (:mod:`rotbeam.blade.uniform`)."""
        b = self.blade
        return Blade.uniform(
            length=b.length,
            flexural_rigidity=b.flexural_rigidity,
            mass_per_length=b.mean_mass_per_length,
            hub_radius=b.hub_radius,
            hub_mass=0.0,
            hub_inertia=self.hub_inertia,
        )

    @cached_property
    def _all(self) -> tuple[float, LazyTensors]:
        return modal_tensors(self.blade, self.shapes, self.reference_stiffness)

    def coefficients(self, mode: int | str = 1) -> Coefficients:
        """beta_1 ... beta_13 of one basis mode (the diagonal of the tensors).

        Parameters
        ----------
        mode : int or str
            Label or 1-based number.

        Returns
        -------
        Coefficients
            The mode's betas and frequency scales.

        Notes
        -----
        ``omega_n = sqrt(beta^2 beta_5 / beta_4)`` is the mode's nonrotating Rayleigh
        frequency (rad/s); ``k = (beta_5 / beta_4)^(1/4)``, both as for the uniform
        beam (where they are the clamped-free ``k_i`` and ``k_i^2 beta``).
        """
        beta1, tensors = self._all
        scale = self.reference_beam
        return diagonal(
            beta1 + scale.hub_inertia_value / scale.inertia_scale,
            tensors,
            self.index(mode) - 1,
            scale,
        )

    def tensors(self, n_modes: int | None = None) -> LazyTensors:
        """The tensors ``"beta2" ... "beta13"`` over the first basis modes.

        Parameters
        ----------
        n_modes : int or None
            Modes (all by default).

        Returns
        -------
        LazyTensors
            Name -> ndarray (the quartic tensors computed on first use).
        """
        n = (
            len(self.labels)
            if n_modes is None
            else v.integer("n_modes", n_modes, minimum=1, maximum=len(self.labels))
        )
        full = self._all[1]
        return full if n == len(self.labels) else full.sliced(n)

    @cached_property
    def table(self) -> list[dict]:
        """JSON-ready single-mode coefficients of every basis mode, with labels."""
        return [
            {"label": label, **self.coefficients(i + 1).to_dict()}
            for i, label in enumerate(self.labels)
        ]


def blade_basis(
    blade: Blade,
    rpm: float | None = None,
    *,
    n_modes: int = DEFAULT_MODES,
    discretisation: Discretisation = Discretisation(),
    hub_inertia: float = 0.0,
) -> BladeBasis:
    """The blade's linear modes at ``rpm`` as the shortening models' basis.

    Parameters
    ----------
    blade : Blade
        The description.
    rpm : float or None
        Rotor speed (rpm) of the modes; ``None`` takes the file's (0 if none). At a
        held speed, the modes at that speed make the single-mode linear frequency of
        PM and KM equal the blade's own (Campbell) frequency.
    n_modes : int
        Modes in the basis (ascending frequency).
    discretisation : Discretisation
        The finite-element mesh.
    hub_inertia : float
        ``I_H`` (kg m^2), >= 0, for ``beta_1``.

    Returns
    -------
    BladeBasis
        The basis and its coefficients (computed on first use).

    Examples
    --------
    >>> from rotbeam import TABLE2, mode_coefficients
    >>> b = blade_basis(TABLE2, 0.0, n_modes=2)
    >>> b.labels, round(b.coefficients("1st edge").beta7, 5)
    (('1st flap', '1st edge'), 0.34742)
    """
    hub_inertia = v.real("hub_inertia", hub_inertia, minimum=0.0, strict=False)
    modes = blade_modes(blade, rpm, n_modes=n_modes, discretisation=discretisation)
    return BladeBasis(blade, mode_shapes(modes), modes, hub_inertia)
