"""Map (ENU) <-> PX4 local NED with an offset origin; every conversion via core.frames."""

from __future__ import annotations

import math
from typing import Optional, Sequence

from fm_planner_core.frames import (enu_to_ned, ned_to_enu, quat_from_euler,
                                    quat_ned_frd_to_enu_flu, yaw_enu_to_ned, yaw_ned_to_enu)

from .mavlink_link import LinkSnapshot
from .offboard import Setpoint, VehicleSnapshot


class LocalFrame:
    """PX4's local NED frame whose origin sits at ``origin_enu`` in the map [m].

    The axes are assumed aligned with the map's (PX4's local frame is north-aligned; the
    map is ENU), so only the origin differs. ``ground_offset`` [m] is how far above the
    ground's map height PX4's z estimate read the ground when the vehicle last armed
    (:attr:`fm_planner_exec.offboard.OffboardController.ground_offset`; 0 before): it is
    taken off every z read and put back on every z sent, so map altitudes are heights
    above the ground the vehicle took off from, whatever the estimator's bias.
    """

    def __init__(self, origin_enu: Sequence[float] = (0.0, 0.0, 0.0)):
        o = tuple(float(v) for v in origin_enu)
        if len(o) != 3 or not all(math.isfinite(v) for v in o):
            raise ValueError(f'local_origin_enu must be 3 finite numbers, got {origin_enu!r}')
        self.origin = o
        self.ground_offset = 0.0

    def to_map(self, p_ned: Sequence[float]) -> tuple[float, float, float]:
        e = ned_to_enu(p_ned)
        return (e[0] + self.origin[0], e[1] + self.origin[1],
                e[2] + self.origin[2] - self.ground_offset)

    def to_local(self, p_map: Sequence[float]) -> tuple[float, float, float]:
        return enu_to_ned((float(p_map[0]) - self.origin[0], float(p_map[1]) - self.origin[1],
                           float(p_map[2]) - self.origin[2] + self.ground_offset))

    @staticmethod
    def velocity_to_local(v_map: Sequence[float]) -> tuple[float, float, float]:
        return enu_to_ned(v_map)

    def setpoint_to_local(self, sp: Setpoint):
        """(position NED, yaw NED, velocity NED or None) for the link."""
        vel = None if sp.velocity is None else self.velocity_to_local(sp.velocity)
        return self.to_local(sp.position), yaw_enu_to_ned(sp.yaw), vel

    def vehicle(self, s: LinkSnapshot) -> VehicleSnapshot:
        """The controller's map-frame view of a link snapshot."""
        pos = None if s.position_ned is None else self.to_map(s.position_ned)
        yaw = None if s.attitude is None else yaw_ned_to_enu(s.attitude[2])
        vel = None if s.velocity_ned is None else ned_to_enu(s.velocity_ned)
        return VehicleSnapshot(heartbeat_time=s.heartbeat_time, custom_mode=s.custom_mode,
                               armed=s.armed, landed_state=s.landed_state, position=pos,
                               position_time=s.position_time, yaw=yaw, acks=s.acks,
                               statustexts=s.statustexts, velocity=vel)

    @staticmethod
    def attitude_enu(rpy_ned: Optional[Sequence[float]]) -> tuple[float, float, float, float]:
        """Quaternion (w, x, y, z) of the FLU body in ENU from PX4's roll/pitch/yaw."""
        if rpy_ned is None:
            return (1.0, 0.0, 0.0, 0.0)
        return quat_ned_frd_to_enu_flu(quat_from_euler(*rpy_ned))
