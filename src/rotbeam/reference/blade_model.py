r"""Exudyn models of a real blade at a held rotor speed: ANCF cables with per-element sections.

Inertial frame, rotor axis ``e_z``, hub centre at the origin. The blade is ``n``
equal ANCF cable elements (cubic Hermite positions, exact axial strain ``|r'| - 1``
and exact curvature: a geometrically exact Euler-Bernoulli beam), each with its own
mass per length, bending stiffness and the common axial stiffness ``EA``:

* ``dimension=2``: ``ObjectANCFCable2D`` on ``NodePoint2DSlope1`` nodes, in the
  plane of rotation (edgewise bending, the uniform reference's element);
* ``dimension=3``: ``ObjectANCFCable`` on ``NodePointSlope1`` nodes, free to bend
  out of the plane of rotation and in it (flapwise bending).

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

__all__ = ["BladeRun", "simulate_blade"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class BladeRun:
    """One time integration: the tip deflection in the rotating (hub) frame.

    ``tip`` is the deflection along the run's direction (m): in the plane of rotation
    for ``dimension=2`` (edgewise), out of it (``z``) for ``dimension=3`` (flapwise);
    ``tip_inplane`` is the in-plane tip deflection (m) in both cases.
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
    dimension: int,
    coordinates: np.ndarray,
    velocities: np.ndarray,
    element_mass: np.ndarray,
    element_stiffness: np.ndarray,
    axial_stiffness: float,
    length: float,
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
    dimension : {2, 3}
        Planar (rotor plane) or spatial cable.
    coordinates, velocities : ndarray
        Nodal ``(x, y, x', y')`` (2D) or ``(x, y, z, x', y', z')`` (3D) at ``t = 0`` (m, -)
        and their time derivatives, shape ``(nodes, 2 * dimension)``, inertial frame.
    element_mass : ndarray
        Mass per length of each element (kg/m).
    element_stiffness : ndarray
        Bending stiffness of each element (N m^2).
    axial_stiffness : float
        ``EA`` (N).
    length : float
        Blade length ``L`` (m); the elements are equal.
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
    """
    import exudyn as exu
    from exudyn import itemInterface as ii

    n_el = element_mass.size
    nc = 2 * dimension
    pos = list(range(dimension))
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    node_type = ii.NodePoint2DSlope1 if dimension == 2 else ii.NodePointSlope1
    cable = ii.ObjectANCFCable2D if dimension == 2 else ii.ObjectANCFCable
    h = length / n_el
    nodes = []
    for j, (x0, v0) in enumerate(zip(coordinates, velocities)):
        ref = np.zeros(nc)
        ref[0] = hub_radius + j * h  # straight reference blade along x
        ref[dimension] = 1.0
        nodes.append(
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
                length=h,
                massPerLength=float(element_mass[j]),
                bendingStiffness=float(element_stiffness[j]),
                axialStiffness=float(axial_stiffness),
                nodeNumbers=[nodes[j], nodes[j + 1]],
            )
        )
    m_root = mbs.AddMarker(ii.MarkerNodeCoordinates(nodeNumber=nodes[0]))
    m_root_copy = mbs.AddMarker(ii.MarkerNodeCoordinates(nodeNumber=nodes[0]))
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
        ref_tip = np.array(mbs.GetNodeParameter(nodes[-1], "referenceCoordinates"))
        for k in pos:
            a = mbs.AddMarker(ii.MarkerNodeCoordinate(nodeNumber=nodes[-1], coordinate=k))
            b = mbs.AddMarker(ii.MarkerNodeCoordinate(nodeNumber=mass_node, coordinate=k))
            # mass-node coordinate (absolute) = tip reference + tip displacement
            mbs.AddObject(ii.ObjectConnectorCoordinate(markerNumbers=[a, b], offset=ref_tip[k]))
    out = exu.OutputVariableType
    s_tip = mbs.AddSensor(
        ii.SensorNode(nodeNumber=nodes[-1], storeInternal=True, outputVariableType=out.Position)
    )
    mbs.Assemble()

    ss = exu.SimulationSettings()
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
    status, message = STATUS.SOLVER_FAILED, ""
    # Newton may fail on the start-up solve for the initial accelerations (fine meshes at
    # speed) or stall on round-off: retry without that solve (zero initial acceleration
    # in the hub frame's stead; the algorithmic damping removes the start-up transient),
    # then with a 10x looser tolerance.
    retries = ("", "zero initial acceleration", "10x Newton tolerance")
    for attempt, how in enumerate(retries):
        if attempt == 1:
            ti.generalizedAlpha.computeInitialAccelerations = False
        elif attempt == 2:
            ti.newton.relativeTolerance *= 10.0
            ti.newton.absoluteTolerance *= 100.0
        try:
            ok = mbs.SolveDynamic(ss, showHints=False)
            status, message = (
                (STATUS.OK, "completed") if ok is not False else (STATUS.SOLVER_FAILED, "")
            )
        except Exception as exc:  # Exudyn raises its own SolverError/InternalError types
            status, message = STATUS.SOLVER_FAILED, f"{type(exc).__name__}: {exc}"
        if status == "ok":
            retry = f" (retry: {how})" if how else ""
            break
        log.info("Exudyn Newton failed (attempt %d of %d)", attempt + 1, len(retries))
    wall = time.perf_counter() - start
    if status != "ok":
        log.warning("Exudyn run failed: %s", message)
        empty = np.zeros(0)
        return BladeRun(empty, empty, empty, int(steps), wall, status, message)
    tip = np.asarray(mbs.GetSensorStoredData(s_tip))
    t, x, y = tip[:, 0], tip[:, 1], tip[:, 2]
    th = hub_speed * t
    inplane = -np.sin(th) * x + np.cos(th) * y
    along = inplane if dimension == 2 else tip[:, 3]
    return BladeRun(
        t,
        along,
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
