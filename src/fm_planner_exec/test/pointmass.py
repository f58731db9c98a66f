"""A PX4-like point mass for follower tests: P position loop + velocity feed-forward,
speed and acceleration limits, physics at 250 Hz, setpoints sampled and held."""

from __future__ import annotations

import numpy as np


class PointMass:
    def __init__(self, position, kp: float = 0.95, v_max: float = 3.0, a_max: float = 3.0):
        self.p = np.asarray(position, dtype=float).copy()
        self.v = np.zeros(3)
        self.kp, self.v_max, self.a_max = kp, v_max, a_max

    def step(self, sp_pos, sp_vel, dt: float) -> None:
        v_sp = np.asarray(sp_vel, dtype=float) + self.kp * (np.asarray(sp_pos) - self.p)
        n = np.linalg.norm(v_sp)
        if n > self.v_max:
            v_sp *= self.v_max / n
        dv = v_sp - self.v
        # First-order velocity response (time constant 0.2 s) under an accel limit.
        a = dv / 0.2
        na = np.linalg.norm(a)
        if na > self.a_max:
            a *= self.a_max / na
        self.v += a * dt
        self.p += self.v * dt


def fly(follower_factory, start, rate_hz: float, t_max: float = 60.0, physics_hz: float = 250.0):
    """Fly a follower at ``rate_hz`` setpoints; returns (times, positions, arrival time)."""
    pm = PointMass(start)
    dt = 1.0 / physics_hz
    fol = follower_factory(1.0 / rate_hz)
    next_sp = 0.0
    out = None
    ts, ps = [], []
    t = 0.0
    arrival = None
    steps = int(t_max * physics_hz)
    for k in range(steps):
        t = k * dt
        if t >= next_sp - 1e-12:
            out = fol.update(pm.p, t)
            next_sp += 1.0 / rate_hz
            if out.reached and arrival is None:
                arrival = t
                break
        pm.step(out.position, out.velocity, dt)
        ts.append(t)
        ps.append(pm.p.copy())
    return np.asarray(ts), np.asarray(ps), arrival
