"""FakePX4 with the PX4-like point mass of ``pointmass.py`` as its OFFBOARD dynamics, and
the velocity and yaw in its snapshots (what the safety monitor needs)."""

from __future__ import annotations

import math

import numpy as np

from fakepx4 import OFFBOARD, FakePX4
from pointmass import PointMass
from fm_planner_exec.offboard import VehicleSnapshot


class DynPX4(FakePX4):
    def __init__(self, start=(0.0, 0.0, 0.0), a_max: float = 3.0, yaw: float = 0.0, **kw):
        super().__init__(start, **kw)
        self.pm = PointMass(start, a_max=a_max)
        self.yaw = yaw
        self.track: list[tuple[float, np.ndarray]] = []

    def move_offboard(self, dt):
        vel = self.sp.velocity if self.sp.velocity is not None else (0.0, 0.0, 0.0)
        self.pm.p = self.pos.copy()
        self.pm.step(self.sp.position, vel, dt)
        # Yaw follows its setpoint at up to 1 rad/s.
        e = math.atan2(math.sin(self.sp.yaw - self.yaw), math.cos(self.sp.yaw - self.yaw))
        self.yaw += max(-dt, min(dt, e))
        self.pos = self.pm.p.copy()

    def advance(self, dt):
        super().advance(dt)
        if not (self.armed and self.mode == OFFBOARD):
            self.pm.v[:] = 0.0
        self.track.append((self.t, self.pos.copy()))

    def snapshot(self) -> VehicleSnapshot:
        s = super().snapshot()
        return VehicleSnapshot(heartbeat_time=s.heartbeat_time, custom_mode=s.custom_mode,
                               armed=s.armed, landed_state=s.landed_state, position=s.position,
                               position_time=s.position_time, yaw=self.yaw, acks=s.acks,
                               statustexts=s.statustexts, velocity=tuple(self.pm.v))
