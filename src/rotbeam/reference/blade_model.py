r"""Exudyn model of a real blade at a held rotor speed: planar ANCF cables, per-element
sections (the independent check of the exact rod on untwisted blades).

Inertial frame, rotor axis ``e_z``, hub centre at the origin. The blade is a chain of
ANCF cable elements (cubic Hermite positions, exact axial strain ``|r'| - 1`` and exact
curvature: a geometrically exact Euler-Bernoulli beam), each with its own length,
mass per length and bending stiffness and the common axial stiffness ``EA``:
``ObjectANCFCable2D`` on ``NodePoint2DSlope1`` nodes, in the plane of rotation
(edgewise bending, the uniform reference's element). (Exudyn's spatial cable has one
bending stiffness for both directions, so it cannot carry a blade's flap and edge
stiffness: flapwise runs use the exact rod alone.)

The held rotor speed is a prescribed rotation of the clamp: the root node sits at
``R_H (cos Omega t, sin Omega t, 0)`` and its slope points along the rotating radius
(``-x' sin + y' cos = 0``, and ``z' = 0`` in 3D); the slope length stays free, so the
root can stretch. Centrifugal and Coriolis loads are then the inertial motion of the
cable itself; nothing is imposed in a rotating frame. A tip mass is a mass point tied
to the tip node's position. Generalized-alpha time integration at a fixed step, full
Newton (the Jacobian turns with the blade).
"""

from __future__ import annotations

import logging
import math
import os
import time
from dataclasses import dataclass

import numpy as np

from .. import status as STATUS
from .model import solve_with_retries

__all__ = ["BladeRun", "simulate_blade"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class BladeRun:
    """One time integration: the tip deflection in the rotating (hub) frame.

    ``tip`` and ``tip_inplane`` are both the in-plane tip deflection (m).
    """

    t: np.ndarray
    tip: np.ndarray
    tip_inplane: np.ndarray
    steps: int
    wall_time: float
    status: str
    message: str


def simulate_blade(
    *,
    coordinates: np.ndarray,
    velocities: np.ndarray,
    element_mass: np.ndarray,
    element_stiffness: np.ndarray,
    axial_stiffness: float,
    nodes: np.ndarray,
    hub_radius: float,
    hub_speed: float,
    tip_mass: float,
    end_time: float,
    steps: int,
    spectral_radius: float = 0.9,
    newton_tolerance: float = 1e-5,
) -> BladeRun:
    """Integrate the blade from the given nodal state for ``end_time`` s in ``steps`` steps.

    Parameters
    ----------
    coordinates, velocities : ndarray
        Nodal ``(x, y, x', y')`` at ``t = 0`` (m, -) and their time derivatives, shape
        ``(nodes, 4)``, inertial frame.
    element_mass : ndarray
        Mass per length of each element (kg/m).
    element_stiffness : ndarray
        Bending stiffness of each element (N m^2).
    axial_stiffness : float
        ``EA`` (N).
    nodes : ndarray
        Node positions along the blade from the root (m).
    hub_radius : float
        Root radius ``R_H`` (m).
    hub_speed : float
        Held rotor speed ``Omega`` (rad/s).
    tip_mass : float
        Point mass at the tip (kg).
    spectral_radius : float
        Generalized-alpha ``rho_infinity`` (0.9 damps the stiff axial modes).
    newton_tolerance : float
        Newton relative tolerance.

    Returns
    -------
    BladeRun
        The record, or an empty one with the failure's status.
    """
    from .model import solver_output_to_stderr

    with solver_output_to_stderr():  # Exudyn's C++ messages: stdout stays clean for JSON
        return _simulate_blade(
            coordinates=coordinates,
            velocities=velocities,
            element_mass=element_mass,
            element_stiffness=element_stiffness,
            axial_stiffness=axial_stiffness,
            nodes=nodes,
            hub_radius=hub_radius,
            hub_speed=hub_speed,
            tip_mass=tip_mass,
            end_time=end_time,
            steps=steps,
            spectral_radius=spectral_radius,
            newton_tolerance=newton_tolerance,
        )


def _simulate_blade(
    *,
    coordinates: np.ndarray,
    velocities: np.ndarray,
    element_mass: np.ndarray,
    element_stiffness: np.ndarray,
    axial_stiffness: float,
    nodes: np.ndarray,
    hub_radius: float,
    hub_speed: float,
    tip_mass: float,
    end_time: float,
    steps: int,
    spectral_radius: float,
    newton_tolerance: float,
) -> BladeRun:
    import exudyn as exu
    from exudyn import itemInterface as ii

    dimension = 2
    n_el = element_mass.size
    nc = 2 * dimension
    pos = list(range(dimension))
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    node_type = ii.NodePoint2DSlope1
    cable = ii.ObjectANCFCable2D
    lengths = np.diff(nodes)
    node_ids = []
    for s_j, x0, v0 in zip(nodes, coordinates, velocities):
        ref = np.zeros(nc)
        ref[0] = hub_radius + s_j  # straight reference blade along x
        ref[dimension] = 1.0
        node_ids.append(
            mbs.AddNode(
                node_type(
                    referenceCoordinates=list(ref),
                    initialCoordinates=list(x0 - ref),
                    initialVelocities=list(v0),
                )
            )
        )
    for j in range(n_el):
        mbs.AddObject(
            cable(
                length=float(lengths[j]),
                massPerLength=float(element_mass[j]),
                bendingStiffness=float(element_stiffness[j]),
                axialStiffness=float(axial_stiffness),
                nodeNumbers=[node_ids[j], node_ids[j + 1]],
            )
        )
    m_root = mbs.AddMarker(ii.MarkerNodeCoordinates(nodeNumber=node_ids[0]))
    m_root_copy = mbs.AddMarker(ii.MarkerNodeCoordinates(nodeNumber=node_ids[0]))
    clamp, clamp_jac = _clamp(dimension, hub_radius, hub_speed)
    mbs.AddObject(
        ii.ObjectConnectorCoordinateVector(
            markerNumbers=[m_root_copy, m_root],
            scalingMarker0=np.zeros((len(clamp(None, 0.0, 0, np.zeros(2 * nc), None, False)), nc)),
            constraintUserFunction=clamp,
            jacobianUserFunction=clamp_jac,
        )
    )
    if tip_mass > 0.0:
        tip0, tipv = coordinates[-1], velocities[-1]
        mass_node = mbs.AddNode(
            (ii.NodePoint2D if dimension == 2 else ii.NodePoint)(
                referenceCoordinates=[0.0] * dimension,
                initialCoordinates=list(tip0[pos]),
                initialVelocities=list(tipv[pos]),
            )
        )
        mass_type = ii.ObjectMassPoint2D if dimension == 2 else ii.ObjectMassPoint
        mbs.AddObject(mass_type(physicsMass=tip_mass, nodeNumber=mass_node))
        ref_tip = np.array(mbs.GetNodeParameter(node_ids[-1], "referenceCoordinates"))
        for k in pos:
            a = mbs.AddMarker(ii.MarkerNodeCoordinate(nodeNumber=node_ids[-1], coordinate=k))
            b = mbs.AddMarker(ii.MarkerNodeCoordinate(nodeNumber=mass_node, coordinate=k))
            # mass-node coordinate (absolute) = tip reference + tip displacement
            mbs.AddObject(ii.ObjectConnectorCoordinate(markerNumbers=[a, b], offset=ref_tip[k]))
    out = exu.OutputVariableType
    s_tip = mbs.AddSensor(
        ii.SensorNode(nodeNumber=node_ids[-1], storeInternal=True, outputVariableType=out.Position)
    )
    mbs.Assemble()

    ss = exu.SimulationSettings()
    ss.linearSolverType = exu.LinearSolverType.EigenSparse  # type: ignore[attr-defined]
    ti = ss.timeIntegration
    ti.endTime = end_time
    ti.numberOfSteps = int(steps)
    ti.verboseMode = int(os.environ.get("ROTBEAM_EXUDYN_VERBOSE", "0"))
    ti.adaptiveStep = False  # a failed Newton step is a failure, not an endless retry
    ti.generalizedAlpha.spectralRadius = spectral_radius
    ti.newton.relativeTolerance = newton_tolerance
    ti.newton.maxIterations = 25
    ti.newton.useModifiedNewton = False
    ss.solution.sensors.writePeriod = end_time / steps
    ss.solution.file.write = False
    start = time.perf_counter()
    # Newton may fail on the start-up solve for the initial accelerations (fine meshes at
    # speed) or stall on round-off: retry without that solve (zero initial acceleration
    # in the hub frame's stead; the algorithmic damping removes the start-up transient),
    # then with a 10x looser tolerance.

    def no_initial_solve() -> None:
        ti.generalizedAlpha.computeInitialAccelerations = False

    def looser() -> None:
        ti.newton.relativeTolerance *= 10.0
        ti.newton.absoluteTolerance *= 100.0

    ok, message, how = solve_with_retries(
        lambda: mbs.SolveDynamic(ss, showHints=False),
        [("zero initial acceleration", no_initial_solve), ("10x Newton tolerance", looser)],
        logger=log,
        what=f"Exudyn planar blade, {n_el} elements, {steps} steps",
    )
    status = STATUS.OK if ok else STATUS.SOLVER_FAILED
    retry = f" (retry: {how})" if how else ""
    wall = time.perf_counter() - start
    if status != "ok":
        log.warning("Exudyn run failed: %s", message)
        empty = np.zeros(0)
        return BladeRun(empty, empty, empty, int(steps), wall, status, message)
    tip = np.asarray(mbs.GetSensorStoredData(s_tip))
    t, x, y = tip[:, 0], tip[:, 1], tip[:, 2]
    th = hub_speed * t
    inplane = -np.sin(th) * x + np.cos(th) * y
    return BladeRun(
        t,
        inplane,
        inplane,
        int(steps),
        wall,
        "ok",
        f"{steps} steps, {n_el} elements, {wall:.2f} s{retry}",
    )


def _clamp(dimension: int, r_h: float, speed: float):
    r"""The root clamp on the rotating radius, as a user constraint with exact Jacobian.

    Exudyn passes both markers' coordinates (the root node twice, with reference
    values); only the second copy carries the Jacobian. With ``theta = Omega t``:
    ``x - R cos theta = 0``, ``y - R sin theta = 0``, ``-x' sin theta + y' cos theta = 0``,
    and in 3D also ``z = 0`` and ``z' = 0``.
    """
    nc = 2 * dimension

    def values(t: float, q: np.ndarray) -> np.ndarray:
        c, s = math.cos(speed * t), math.sin(speed * t)
        r = q[nc:]
        if dimension == 2:
            return np.array([r[0] - r_h * c, r[1] - r_h * s, -r[2] * s + r[3] * c])
        return np.array([r[0] - r_h * c, r[1] - r_h * s, r[2], -r[3] * s + r[4] * c, r[5]])

    def jac(t: float) -> np.ndarray:
        c, s = math.cos(speed * t), math.sin(speed * t)
        if dimension == 2:
            rows = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, -s, c]]
        else:
            rows = [
                [1, 0, 0, 0, 0, 0],
                [0, 1, 0, 0, 0, 0],
                [0, 0, 1, 0, 0, 0],
                [0, 0, 0, -s, c, 0],
                [0, 0, 0, 0, 0, 1],
            ]
        r = np.array(rows, dtype=float)
        return np.hstack([np.zeros_like(r), r])

    def rates(t: float, q: np.ndarray, q_t: np.ndarray) -> np.ndarray:
        c, s = math.cos(speed * t), math.sin(speed * t)
        r, r_t = q[nc:], q_t[nc:]
        w = speed
        if dimension == 2:
            return np.array(
                [
                    r_t[0] + r_h * w * s,
                    r_t[1] - r_h * w * c,
                    -r_t[2] * s + r_t[3] * c - w * (r[2] * c + r[3] * s),
                ]
            )
        return np.array(
            [
                r_t[0] + r_h * w * s,
                r_t[1] - r_h * w * c,
                r_t[2],
                -r_t[3] * s + r_t[4] * c - w * (r[3] * c + r[4] * s),
                r_t[5],
            ]
        )

    def constraint(mbs, t, item, q, q_t, velocity_level):
        if velocity_level:
            return rates(t, np.asarray(q), np.asarray(q_t))
        return values(t, np.asarray(q))

    def jacobian(mbs, t, item, q, q_t, velocity_level):
        return jac(t)  # the same matrix for positions and for velocities

    return constraint, jacobian
