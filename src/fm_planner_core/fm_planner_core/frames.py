"""ENU (ROS, REP-103) <-> NED (MAVLink/PX4) conversions; the only place they live.

World frames: ROS ``map`` is East-North-Up, PX4's local frame is North-East-Down.
Body frames: ROS ``base_link`` is Forward-Left-Up (FLU), PX4's is Forward-Right-Down
(FRD). Quaternions are (w, x, y, z) tuples, Hamilton convention.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

# Maps an ENU vector to the same vector in NED (self-inverse).
_T = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
# Maps an FLU body vector to FRD (self-inverse).
_F = np.diag([1.0, -1.0, -1.0])


def enu_to_ned(p: Sequence[float]) -> tuple[float, float, float]:
    """Position or velocity ENU -> NED: (x_n, y_n, z_n) = (y_e, x_e, -z_e) [m]."""
    return (float(p[1]), float(p[0]), -float(p[2]))


def ned_to_enu(p: Sequence[float]) -> tuple[float, float, float]:
    """Position or velocity NED -> ENU (the same swap; it is its own inverse) [m]."""
    return (float(p[1]), float(p[0]), -float(p[2]))


def wrap_pi(a: float) -> float:
    """Wrap an angle to (-pi, pi] [rad]."""
    a = math.fmod(a + math.pi, 2.0 * math.pi)
    if a <= 0.0:
        a += 2.0 * math.pi
    return a - math.pi


def yaw_enu_to_ned(yaw: float) -> float:
    """Heading ENU (from East, CCW) -> NED (from North, CW) [rad]."""
    return wrap_pi(math.pi / 2.0 - yaw)


def yaw_ned_to_enu(yaw: float) -> float:
    """Heading NED -> ENU [rad]; the same formula, it is an involution."""
    return wrap_pi(math.pi / 2.0 - yaw)


def quat_to_matrix(q: Sequence[float]) -> np.ndarray:
    w, x, y, z = (float(v) for v in q)
    n = math.sqrt(w * w + x * x + y * y + z * z)
    if n == 0.0 or not math.isfinite(n):
        raise ValueError(f'invalid quaternion {q}')
    w, x, y, z = w / n, x / n, y / n, z / n
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def matrix_to_quat(m: np.ndarray) -> tuple[float, float, float, float]:
    """Rotation matrix -> unit quaternion (w, x, y, z) with w >= 0."""
    t = np.trace(m)
    if t > 0.0:
        s = math.sqrt(t + 1.0) * 2.0
        q = (0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s,
             (m[1, 0] - m[0, 1]) / s)
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2]) * 2.0
        q = ((m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s,
             (m[0, 2] + m[2, 0]) / s)
    elif m[1, 1] > m[2, 2]:
        s = math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2]) * 2.0
        q = ((m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s,
             (m[1, 2] + m[2, 1]) / s)
    else:
        s = math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1]) * 2.0
        q = ((m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s,
             (m[1, 2] + m[2, 1]) / s, 0.25 * s)
    q = np.asarray(q, dtype=float)
    q /= np.linalg.norm(q)
    if q[0] < 0.0:
        q = -q
    return tuple(float(v) for v in q)


def quat_enu_flu_to_ned_frd(q: Sequence[float]) -> tuple[float, float, float, float]:
    """Attitude of an FLU body in ENU -> attitude of the FRD body in NED."""
    return matrix_to_quat(_T @ quat_to_matrix(q) @ _F)


def quat_ned_frd_to_enu_flu(q: Sequence[float]) -> tuple[float, float, float, float]:
    """Attitude of an FRD body in NED -> attitude of the FLU body in ENU."""
    return matrix_to_quat(_T @ quat_to_matrix(q) @ _F)


def quat_from_yaw(yaw: float) -> tuple[float, float, float, float]:
    """Quaternion (w, x, y, z) of a pure rotation about z by ``yaw`` [rad]."""
    return (math.cos(yaw / 2.0), 0.0, 0.0, math.sin(yaw / 2.0))


def yaw_from_quat(q: Sequence[float]) -> float:
    """Heading about z of a quaternion (w, x, y, z) [rad]."""
    w, x, y, z = (float(v) for v in q)
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def euler_from_quat(q: Sequence[float]) -> tuple[float, float, float]:
    """Roll, pitch, yaw (ZYX) [rad] of a quaternion (w, x, y, z)."""
    w, x, y, z = (float(v) for v in q)
    roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2.0 * (w * y - z * x))))
    return roll, pitch, yaw_from_quat(q)


def quat_from_euler(roll: float, pitch: float, yaw: float) -> tuple[float, float, float, float]:
    """Quaternion (w, x, y, z) from ZYX roll, pitch, yaw [rad]."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy)
