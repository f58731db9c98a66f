"""Motion-capture forwarding helpers (pure): downsampling and ENU pose -> PX4 vision.

OptiTrack publishes at 120 Hz; PX4's EKF2 wants external vision at 30-50 Hz. The
:class:`Downsampler` passes an input sample whenever the output schedule is due, so the
long-run output rate equals the target (120 -> 50 Hz alternates 2- and 3-sample gaps)
without drift, and never forwards one sample twice or a sample older than the last.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional, Sequence

from fm_planner_core.frames import enu_to_ned, euler_from_quat, quat_enu_flu_to_ned_frd


class Downsampler:
    """Rate limiter on sample times: ``accept(t)`` says whether to forward the sample."""

    def __init__(self, rate_hz: float):
        if not (math.isfinite(rate_hz) and rate_hz > 0.0):
            raise ValueError(f'rate must be > 0, got {rate_hz}')
        self.period = 1.0 / float(rate_hz)
        self._next: Optional[float] = None
        self._last: Optional[float] = None

    def accept(self, t: float) -> bool:
        if not math.isfinite(t):
            return False
        if self._last is not None and t <= self._last:
            return False          # stale or repeated sample
        if self._next is None or t >= self._next:
            if self._next is None or t - self._next > self.period:
                # First sample, or a gap in the input: restart the schedule here.
                self._next = t + self.period
            else:
                self._next += self.period
            self._last = t
            return True
        return False


@dataclass(frozen=True)
class VisionSample:
    """A VISION_POSITION_ESTIMATE's content: local NED position, FRD-in-NED Euler angles."""

    position_ned: tuple[float, float, float]
    rpy_ned: tuple[float, float, float]


class BadPose(ValueError):
    """A mocap pose with NaN/inf values or a zero quaternion."""


def pose_to_vision(position_enu: Sequence[float], quat_enu: Sequence[float],
                   origin_enu: Sequence[float] = (0.0, 0.0, 0.0)) -> VisionSample:
    """Map-frame ENU pose of the FLU body (quaternion w, x, y, z) -> PX4 vision sample.

    ``origin_enu`` is where PX4's local NED origin lies in the map [m].
    """
    p = [float(v) for v in position_enu]
    q = [float(v) for v in quat_enu]
    if len(p) != 3 or len(q) != 4 or not all(math.isfinite(v) for v in p + q):
        raise BadPose(f'mocap pose is not finite: position {p}, orientation {q}')
    if math.sqrt(sum(v * v for v in q)) < 1e-6:
        raise BadPose('mocap orientation quaternion is zero')
    rel = [p[i] - float(origin_enu[i]) for i in range(3)]
    q_ned = quat_enu_flu_to_ned_frd(q)
    return VisionSample(enu_to_ned(rel), euler_from_quat(q_ned))
