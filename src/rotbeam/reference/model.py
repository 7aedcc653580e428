"""The Exudyn model: 2D ANCF cables clamped to a rigid hub (Exudyn imported here only).

Inertial frame, hub centre fixed at the origin. The hub is a ``NodeRigidBody2D``
+ ``ObjectRigidBody2D`` (mass ``M_H``, inertia ``I_H``) whose ``x, y`` are
constrained to ground; its angle is either held at constant speed by a
velocity-level ``ObjectConnectorCoordinate`` (``theta_dot = Omega``, the
situation of eq. 38) or left free (optionally driven by a constant torque).
The beam is ``elements`` ``ObjectANCFCable2D`` on ``NodePoint2DSlope1`` nodes
(cubic Hermite positions, exact axial strain ``|r'| - 1`` and curvature: a
geometrically exact planar Euler-Bernoulli beam). The clamp is an
``ObjectJointGeneric`` between a rigid marker on the hub rim ``(R_H, 0)`` and the
root node's rigid marker, locking ``x, y`` and the rotation about ``z`` (not the
slope length, so the root can stretch). Time integration: generalized-alpha
(``spectral_radius = 1``: trapezoidal, no numerical damping), fixed step.
"""

from __future__ import annotations

import contextlib
import ctypes
import logging
import math
import os
import sys
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass

import numpy as np

from ..blade.description import Blade
from ..status import SOLVER_FAILED
from .initial import InitialState

__all__ = [
    "Run",
    "simulate",
    "solver_output_to_stderr",
    "captured_solver_output",
    "solve_with_retries",
]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Run:
    """One Exudyn time integration: hub-frame tip record and bookkeeping."""

    t: np.ndarray
    tip_y: np.ndarray  # hub-frame tip deflection (m)
    hub_speed: np.ndarray  # theta_dot (rad/s)
    steps: int
    wall_time: float
    status: str
    message: str


def _flush_c_stdio() -> None:
    """Flush the C library's stdio buffers (``fflush(NULL)``), where C++ output waits."""
    try:
        ctypes.CDLL(None).fflush(None)
    except (OSError, AttributeError):  # pragma: no cover - no libc symbols (Windows)
        pass


_redirect_lock = threading.Lock()
_redirect_state = {"depth": 0, "saved": -1}  # fd 1 is process-wide: one redirection


@contextlib.contextmanager
def solver_output_to_stderr() -> Iterator[None]:
    """Send everything written to stdout inside the block to stderr instead.

    Exudyn's C++ core prints warnings and "SOLVER FAILED" banners on file descriptor
    1, past Python's ``sys.stdout``; a caller that prints JSON on stdout must get
    the JSON alone. So fd 1 itself is pointed at fd 2 (``os.dup2``) for the block
    and restored after it, with the C and Python buffers flushed at each switch;
    Python-level writes to ``sys.stdout`` follow ``sys.stderr``. File descriptors
    are shared by all threads, so nested or concurrent blocks (threaded sweep
    workers) share one redirection, undone when the last block exits. When stdout
    has no file descriptor (a captured stream) only the Python-level redirection
    applies.
    """
    with _redirect_lock:
        if _redirect_state["depth"] == 0:
            _redirect_state["saved"] = _point_stdout_at_stderr()
        _redirect_state["depth"] += 1
    try:
        with contextlib.redirect_stdout(sys.stderr):
            yield
            with contextlib.suppress(AttributeError, OSError, ValueError):
                sys.stdout.flush()
    finally:
        with _redirect_lock:
            _redirect_state["depth"] -= 1
            if _redirect_state["depth"] == 0:
                _restore_stdout(_redirect_state["saved"])
                _redirect_state["saved"] = -1


class CapturedOutput:
    """What a solver wrote to file descriptor 1 inside :func:`captured_solver_output`."""

    def __init__(self) -> None:
        self.text = ""


@contextlib.contextmanager
def captured_solver_output() -> Iterator[CapturedOutput]:
    """Collect what the block writes to file descriptor 1 (and ``sys.stdout``) as text.

    Exudyn's warnings and "SOLVER FAILED" banners are written by its C++ core on fd 1.
    Inside the block fd 1 points at a temporary file; afterwards it is restored and the
    text is in the yielded object's ``text``, for the caller to log (so a failed attempt
    that a retry superseded is reported as such). Used inside
    :func:`solver_output_to_stderr`, which stays the safety net: nothing reaches stdout.
    """
    import io
    import tempfile

    holder = CapturedOutput()
    with tempfile.TemporaryFile() as tmp:
        with _redirect_lock:
            for stream in (sys.stdout, sys.__stdout__):
                if stream is not None:
                    with contextlib.suppress(AttributeError, OSError, ValueError):
                        stream.flush()
            _flush_c_stdio()
            try:
                saved = os.dup(1)
                os.dup2(tmp.fileno(), 1)
            except OSError:  # no fd 1: nothing to capture at that level
                saved = -1
        buffer = io.StringIO()
        try:
            with contextlib.redirect_stdout(buffer):
                yield holder
        finally:
            with _redirect_lock:
                _flush_c_stdio()
                if saved >= 0:
                    os.dup2(saved, 1)
                    os.close(saved)
            tmp.seek(0)
            raw = tmp.read().decode("utf-8", errors="replace")
            holder.text = (raw + buffer.getvalue()).strip()


def solve_with_retries(
    solve: Callable[[], bool],
    retries: Sequence[tuple[str, Callable[[], None]]],
    *,
    logger: logging.Logger,
    what: str,
) -> tuple[bool, str, str]:
    """Call ``solve`` until it succeeds: first as set up, then after each retry's change.

    Parameters
    ----------
    solve : callable
        One attempt; returns True on success (an exception counts as a failure).
    retries : sequence of (str, callable)
        Name and preparation of each further attempt, in order.
    logger : logging.Logger
        Where the solver's own output and the attempts are reported.
    what : str
        The run, for the log lines.

    Returns
    -------
    tuple
        ``(ok, message, how)``: success, the last failure's message (empty on success)
        and the retry that succeeded (empty if the first attempt did). The solver's text
        of an attempt is logged at INFO (``-v``) when that attempt succeeded, at DEBUG
        (``-vv``) with a note when a later retry superseded it, and at WARNING when every
        attempt failed.
    """
    attempts = [("", lambda: None), *retries]
    failures: list[tuple[str, str]] = []
    for k, (how, prepare) in enumerate(attempts):
        prepare()
        message = ""
        with captured_solver_output() as out:
            try:
                ok = solve() is not False
            except Exception as exc:  # Exudyn raises its own SolverError/InternalError types
                ok, message = False, f"{type(exc).__name__}: {exc}"
        if ok:
            for previous, text in failures:
                if text:
                    logger.debug("%s: superseded attempt output (%s): %s", what, previous, text)
            if k:
                logger.info("%s: %d attempt(s) failed; the retry with %s succeeded", what, k, how)
            if out.text:
                logger.info("%s: solver output: %s", what, out.text)
            return True, "", how
        failures.append((how or "first attempt", out.text))
        logger.info("%s: attempt %d of %d failed %s", what, k + 1, len(attempts), message)
    for previous, text in failures:
        if text:
            logger.warning("%s: solver output (%s): %s", what, previous, text)
    return False, message or "the solver stopped", ""


def _point_stdout_at_stderr() -> int:
    """``dup2(2, 1)``; return a duplicate of the old fd 1 (-1 if there is none)."""
    for stream in (sys.stdout, sys.__stdout__):
        if stream is not None:
            with contextlib.suppress(AttributeError, OSError, ValueError):
                stream.flush()
    _flush_c_stdio()
    try:
        saved = os.dup(1)
        os.dup2(2, 1)
    except OSError:  # no fd 1 or 2 (a daemon with closed descriptors)
        return -1
    return saved


def _restore_stdout(saved: int) -> None:
    _flush_c_stdio()
    if sys.__stdout__ is not None:
        with contextlib.suppress(AttributeError, OSError, ValueError):
            sys.__stdout__.flush()
    if saved >= 0:
        os.dup2(saved, 1)
        os.close(saved)


def simulate(
    beam: Blade,
    state: InitialState,
    *,
    hub_speed: float,
    axial_stiffness: float,
    end_time: float,
    steps: int,
    free_hub: bool = False,
    hub_torque: float = 0.0,
    spectral_radius: float = 1.0,
    newton_tolerance: float = 1e-6,
    hub_angle=None,
    newton_settings: dict | None = None,
) -> Run:
    """Integrate the reference beam from ``state`` for ``end_time`` s in ``steps`` steps.

    Parameters
    ----------
    beam : Blade
        Length, ``EI``, ``rho``, hub radius/mass/inertia.
    state : InitialState
        Nodal coordinates and velocities at ``t = 0`` (inertial = hub frame).
    hub_speed : float
        ``Omega`` (rad/s): held, or the initial speed of a free hub.
    axial_stiffness : float
        ``EA`` (N).
    free_hub : bool
        False: hub speed held by a constraint; True: hub free (torque ``hub_torque``, N m).
    newton_tolerance : float
        Newton relative tolerance; 1e-8 (Exudyn's default) stalls on round-off
        when ``EA l^2/EI`` is large, 1e-6 changes frequencies by < 1e-8.
    hub_angle : callable, optional
        ``theta(t)`` (rad): the hub angle prescribed instead of the held speed
        (``free_hub`` must be False; ``hub_speed`` is then the initial speed).
    newton_settings : dict, optional
        Further Exudyn ``timeIntegration.newton`` settings by name (e.g.
        ``absoluteTolerance``), applied after the defaults above.
    """
    with solver_output_to_stderr():  # Exudyn's C++ messages: stdout stays clean for JSON
        return _simulate(
            beam,
            state,
            hub_speed=hub_speed,
            axial_stiffness=axial_stiffness,
            end_time=end_time,
            steps=steps,
            free_hub=free_hub,
            hub_torque=hub_torque,
            spectral_radius=spectral_radius,
            newton_tolerance=newton_tolerance,
            hub_angle=hub_angle,
            newton_settings=newton_settings,
        )


def _simulate(
    beam: Blade,
    state: InitialState,
    *,
    hub_speed: float,
    axial_stiffness: float,
    end_time: float,
    steps: int,
    free_hub: bool,
    hub_torque: float,
    spectral_radius: float,
    newton_tolerance: float,
    hub_angle,
    newton_settings: dict | None,
) -> Run:
    import exudyn as exu
    from exudyn.itemInterface import (
        LoadTorqueVector,
        MarkerBodyRigid,
        MarkerNodeCoordinate,
        MarkerNodeCoordinates,
        NodePoint2DSlope1,
        NodePointGround,
        NodeRigidBody2D,
        ObjectANCFCable2D,
        ObjectConnectorCoordinate,
        ObjectConnectorCoordinateVector,
        ObjectGround,
        ObjectRigidBody2D,
        SensorNode,
    )

    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    mbs.AddObject(ObjectGround())
    hub_node = mbs.AddNode(
        NodeRigidBody2D(
            referenceCoordinates=[0.0, 0.0, 0.0], initialVelocities=[0.0, 0.0, hub_speed]
        )
    )
    hub = mbs.AddObject(
        ObjectRigidBody2D(
            mass=max(beam.hub_mass, 1e-9),
            inertia=max(beam.hub_inertia_value, 1e-12),
            nodeNumber=hub_node,
        )
    )
    m_ground = mbs.AddMarker(
        MarkerNodeCoordinate(nodeNumber=mbs.AddNode(NodePointGround()), coordinate=0)
    )
    for c in (0, 1):
        m = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=hub_node, coordinate=c))
        mbs.AddObject(ObjectConnectorCoordinate(markerNumbers=[m_ground, m]))
    m_rot = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=hub_node, coordinate=2))
    if not free_hub:
        angle = hub_angle if hub_angle is not None else (lambda t: hub_speed * t)
        mbs.AddObject(
            ObjectConnectorCoordinate(
                markerNumbers=[m_ground, m_rot],
                offsetUserFunction=lambda mbs_, t, item, offset: angle(t),
            )
        )
    n_el = state.s.size - 1
    h = beam.length / n_el
    nodes = []
    for s, x0, v0 in zip(state.s, state.coordinates, state.velocities):
        ref = np.array([beam.hub_radius + s, 0.0, 1.0, 0.0])
        nodes.append(
            mbs.AddNode(
                NodePoint2DSlope1(
                    referenceCoordinates=list(ref),
                    initialCoordinates=list(x0 - ref),
                    initialVelocities=list(v0),
                )
            )
        )
    for j in range(n_el):
        mbs.AddObject(
            ObjectANCFCable2D(
                length=h,
                massPerLength=beam.mean_mass_per_length,
                bendingStiffness=beam.flexural_rigidity,
                axialStiffness=axial_stiffness,
                nodeNumbers=[nodes[j], nodes[j + 1]],
            )
        )
    m_hub = mbs.AddMarker(MarkerBodyRigid(bodyNumber=hub, localPosition=[beam.hub_radius, 0, 0]))
    m_hub_q = mbs.AddMarker(MarkerNodeCoordinates(nodeNumber=hub_node))
    m_root_q = mbs.AddMarker(MarkerNodeCoordinates(nodeNumber=nodes[0]))
    clamp, clamp_jac = _clamp_functions(beam.hub_radius, None if free_hub else angle)
    mbs.AddObject(
        ObjectConnectorCoordinateVector(
            markerNumbers=[m_hub_q, m_root_q],
            scalingMarker0=np.zeros((3, 1)),
            constraintUserFunction=clamp,
            jacobianUserFunction=clamp_jac,
        )
    )
    if free_hub and hub_torque != 0.0:
        mbs.AddLoad(LoadTorqueVector(markerNumber=m_hub, loadVector=[0, 0, hub_torque]))
    out = exu.OutputVariableType
    s_tip = mbs.AddSensor(
        SensorNode(nodeNumber=nodes[-1], storeInternal=True, outputVariableType=out.Position)
    )
    s_rot = mbs.AddSensor(
        SensorNode(nodeNumber=hub_node, storeInternal=True, outputVariableType=out.Coordinates)
    )
    s_vel = mbs.AddSensor(
        SensorNode(nodeNumber=hub_node, storeInternal=True, outputVariableType=out.Coordinates_t)
    )
    mbs.Assemble()

    ss = exu.SimulationSettings()
    ti = ss.timeIntegration
    ti.endTime = end_time
    ti.numberOfSteps = int(steps)
    ti.verboseMode = int(__import__("os").environ.get("ROTBEAM_EXUDYN_VERBOSE", "0"))
    ti.adaptiveStep = False  # a failed Newton step is a failure, not an endless retry
    ti.generalizedAlpha.spectralRadius = spectral_radius
    ti.newton.relativeTolerance = newton_tolerance
    for key, value in (newton_settings or {}).items():
        setattr(ti.newton, key, value)
    ti.newton.maxIterations = 25
    ti.newton.useModifiedNewton = False  # the Jacobian turns with the hub: update it
    ss.solution.sensors.writePeriod = end_time / steps
    ss.solution.file.write = False
    start = time.perf_counter()

    def looser() -> None:  # Newton may stall on round-off: one retry, looser tolerance
        ti.newton.relativeTolerance *= 10.0
        ti.newton.absoluteTolerance *= 100.0

    ok, message, how = solve_with_retries(
        lambda: mbs.SolveDynamic(ss, showHints=False),
        [("10x Newton tolerance", looser)],
        logger=log,
        what=f"Exudyn, {n_el} elements, {steps} steps",
    )
    status = "ok" if ok else SOLVER_FAILED
    wall = time.perf_counter() - start
    if status != "ok":
        log.warning("Exudyn run failed: %s", message)
        empty = np.zeros(0)
        return Run(empty, empty, empty, int(steps), wall, status, message)
    tip = np.asarray(mbs.GetSensorStoredData(s_tip))
    rot = np.asarray(mbs.GetSensorStoredData(s_rot))
    vel = np.asarray(mbs.GetSensorStoredData(s_vel))
    n = min(len(tip), len(rot), len(vel))
    t, x, y, th = tip[:n, 0], tip[:n, 1], tip[:n, 2], rot[:n, 3]
    tip_y = -np.sin(th) * x + np.cos(th) * y
    return Run(
        t,
        tip_y,
        vel[:n, 3],
        int(steps),
        wall,
        "ok",
        f"{steps} steps, {n_el} elements, {wall:.2f} s" + (f" (retry: {how})" if how else ""),
    )


def _clamp_functions(r_h: float, held_angle):
    r"""Clamp of the root node to the hub rim, as a user constraint with exact Jacobian.

    Exudyn passes the marker coordinates *including* reference values: hub
    ``(x_H, y_H, theta)`` and root node ``(x, y, x', y')``:

    .. math:: x - R\cos\theta = 0,\quad y - R\sin\theta = 0,\quad
              -x'\sin\theta + y'\cos\theta = 0,

    i.e. position on the rim and slope along the rotating radius; the slope
    *length* (root axial strain) stays free. With the hub motion given,
    ``held_angle(t)`` (``Omega t`` at held speed) is inserted explicitly, so the
    constraint is linear in
    the coordinates (Exudyn's Newton gets no geometric stiffness from a user
    constraint, and a ``theta``-dependent one converges slowly under the
    large root reaction).
    """

    def angle(t, q):
        return held_angle(t) if held_angle is not None else q[2]

    def jac(t, q):
        th = angle(t, q)
        c, s = math.cos(th), math.sin(th)
        xp, yp = q[5], q[6]
        free = 0.0 if held_angle is not None else 1.0
        return np.array(
            [
                [0.0, 0.0, free * r_h * s, 1.0, 0.0, 0.0, 0.0],
                [0.0, 0.0, -free * r_h * c, 0.0, 1.0, 0.0, 0.0],
                [0.0, 0.0, free * (-c * xp - s * yp), 0.0, 0.0, -s, c],
            ]
        )

    def constraint(mbs, t, item, q, q_t, velocity_level):
        q = np.asarray(q)
        if velocity_level:
            raise NotImplementedError("index-3 solver expected")
        th = angle(t, q)
        c, s = math.cos(th), math.sin(th)
        return np.array([q[3] - r_h * c, q[4] - r_h * s, -q[5] * s + q[6] * c])

    def jacobian(mbs, t, item, q, q_t, velocity_level):
        return jac(t, np.asarray(q))

    return constraint, jacobian
