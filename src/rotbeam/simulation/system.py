"""What the integrator needs from a model, for one mode or N modes alike.

:func:`system` turns a :class:`~rotbeam.HubBeamModel` (one mode, eq. 36) or a
:class:`~rotbeam.models.nmode.MultiModeModel` (N modes) into a :class:`System`: the
kernel's parameter vector and system codes, the state size, and the mode whose
nonrotating frequency ``omega_n`` measures speeds (``Omega = theta_dot /
omega_n``) and frequencies. Nothing downstream asks which kind of model it was.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .. import _validate as v
from ..blade.description import Blade
from ..errors import InputError
from ..models.linear import Hub, linear_frequencies, multimode_linear_frequencies
from ..models.nmode import MultiModeModel
from ..models.single import HubBeamModel
from . import _kernel as k
from ._nmode import nmode_parameters, nmode_state_size
from ._single import PRESCRIBED, model_parameters

__all__ = ["System", "system"]


@dataclass(frozen=True)
class System:
    """A model as the compiled integrator sees it.

    Attributes
    ----------
    model : HubBeamModel or MultiModeModel
    name : str
        Variant name.
    n_modes, mode : int
        Modes in the basis; the mode whose ``omega_n`` measures speed.
    omega_n : float
        That mode's nonrotating natural frequency (rad/s).
    beta1 : float
        Rigid inertia (hub included) in units ``m_b l^2 / 2``.
    params : ndarray
        The kernel's parameter vector.
    coupled, prescribed : int
        Kernel system codes (free hub after a torque; prescribed hub motion).
    state_size : int
        Length of the kernel state.
    """

    model: HubBeamModel | MultiModeModel = field(repr=False)
    name: str
    n_modes: int
    mode: int
    omega_n: float
    beta1: float
    beam: Blade = field(repr=False)
    params: np.ndarray = field(repr=False)
    coupled: int
    prescribed: int
    state_size: int

    def expected_frequency(self, speed_ratio: float, *, hub: Hub = "free") -> float:
        """Highest linear frequency (rad/s) at ``speed_ratio`` (``hub`` free or held),
        at least ``omega_n`` of the highest mode in the basis."""
        if isinstance(self.model, HubBeamModel):
            r2 = linear_frequencies(self.model, [speed_ratio], hub=hub).frequency_squared_ratio[0]
            return self.omega_n * math.sqrt(max(abs(float(r2)), 1.0))
        lin = multimode_linear_frequencies(
            self.model.variant, self.n_modes, [speed_ratio], mode=self.mode, hub=hub, beam=self.beam
        )
        wn = self.model.coefficients.k**2 * math.sqrt(self.beam.beta_squared)
        return float(np.max(wn * np.sqrt(np.maximum(np.abs(lin.frequency_squared_ratio[0]), 1.0))))

    def split(self, samples: np.ndarray) -> dict[str, np.ndarray]:
        """Kernel samples -> ``theta, q (tip / l), theta_dot, q_dot, modal, work``."""
        n = self.n_modes
        if self.state_size == k.NY:
            return {
                "theta": samples[:, 0].copy(),
                "q": samples[:, 1].copy(),
                "theta_dot": samples[:, 2].copy(),
                "q_dot": samples[:, 3].copy(),
                "modal": None,
            }
        modal = samples[:, 1 : 1 + n].copy()
        # every cantilever mode has phi_i(1) = 1: the tip deflection is the sum
        return {
            "theta": samples[:, 0].copy(),
            "q": modal.sum(axis=1),
            "theta_dot": samples[:, 1 + n].copy(),
            "q_dot": samples[:, 2 + n : 2 + 2 * n].sum(axis=1),
            "modal": modal,
        }


def system(model, mode: int | None = None) -> System:
    """The :class:`System` of ``model``; ``mode`` (N-mode models) picks ``omega_n``.

    Raises
    ------
    InputError
        For anything but a single- or N-mode model, or a ``mode`` outside the basis.
    """
    if isinstance(model, HubBeamModel):
        c = model.coefficients
        if mode is not None and int(mode) != c.mode:
            raise InputError(
                f"mode: a single-mode model is measured in its own mode {c.mode}, got {mode!r}"
            )
        return System(
            model,
            model.variant.name,
            1,
            c.mode,
            c.omega_n,
            c.beta1,
            model.beam,
            model_parameters(model),
            k.COUPLED,
            PRESCRIBED,
            k.NY,
        )
    if isinstance(model, MultiModeModel):
        n = model.n_modes
        mode = v.integer("mode", 1 if mode is None else mode, minimum=1, maximum=n)
        mc = model.coefficients
        wn = float(mc.k[mode - 1] ** 2 * math.sqrt(mc.beta_squared))
        return System(
            model,
            model.variant.name,
            n,
            mode,
            wn,
            mc.beta1,
            model.beam,
            nmode_parameters(model),
            k.COUPLED_N,
            k.PRESCRIBED_N,
            nmode_state_size(n),
        )
    raise InputError(
        "model: expected a HubBeamModel (rotbeam.hub_beam_model) or a MultiModeModel "
        f"(rotbeam.models.nmode.multimode_model), got {type(model).__name__}"
    )
