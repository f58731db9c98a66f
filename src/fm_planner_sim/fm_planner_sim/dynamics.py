"""Point-mass quadrotor with a PX4-like cascaded position controller (pure Python).

Everything is in PX4's local frame, NED, z down [m]. The ground is the plane
``z = 0`` (the map origin's floor). The model is deliberately simple but keeps what
judging a planner needs: the multicopter position controller's structure (position P
-> velocity limits -> velocity P -> acceleration limits -> jerk limit), gravity,
a bounded thrust, and ground contact. There is no aerodynamic drag, no wind, no
attitude dynamics beyond a derived tilt, no battery; see README.md.

Scalar math on tuples on purpose: at 250-1000 steps per second numpy's per-call cost
for 3-vectors would dominate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Optional, Sequence

from fm_planner_core.frames import quat_from_euler, wrap_pi

GRAVITY = 9.80665  # [m/s^2]

Vec = tuple[float, float, float]
OptVec = tuple[Optional[float], Optional[float], Optional[float]]


@dataclass
class DynamicsParams:
    """Controller limits and gains; the names follow PX4's parameters.

    Defaults are QAV250-like (a small, fairly tame indoor tuning).
    """

    xy_vel_max: float = 3.0        #: MPC_XY_VEL_MAX [m/s]
    z_vel_max_up: float = 1.5      #: MPC_Z_VEL_MAX_UP [m/s]
    z_vel_max_dn: float = 1.0      #: MPC_Z_VEL_MAX_DN [m/s]
    acc_hor_max: float = 3.0       #: MPC_ACC_HOR_MAX [m/s^2]
    acc_up_max: float = 3.0        #: MPC_ACC_UP_MAX [m/s^2]
    acc_down_max: float = 3.0      #: MPC_ACC_DOWN_MAX [m/s^2]
    jerk_max: float = 8.0          #: MPC_JERK_MAX [m/s^3]
    xy_p: float = 0.95             #: MPC_XY_P [1/s]
    z_p: float = 1.0               #: MPC_Z_P [1/s]
    xy_vel_p: float = 1.8          #: MPC_XY_VEL_P_ACC [1/s]
    z_vel_p: float = 4.0           #: MPC_Z_VEL_P_ACC [1/s]
    tilt_max_deg: float = 45.0     #: MPC_TILTMAX_AIR [deg]
    thrust_to_weight: float = 2.0  #: maximum thrust / weight [-]
    idle_thrust: float = 0.1       #: armed idle thrust / weight [-] (MPC_THR_MIN-like)
    yaw_p: float = 2.8             #: MC_YAW_P [1/s]
    yaw_rate_max_deg: float = 60.0  #: MPC_YAWRAUTO_MAX [deg/s]

    def __post_init__(self):
        for f in fields(self):
            v = getattr(self, f.name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0.0):
                raise ValueError(f'dynamics parameter {f.name} must be finite and > 0, got {v!r}')
        if self.thrust_to_weight <= 1.0:
            raise ValueError('thrust_to_weight must exceed 1 or the vehicle cannot hover')
        if self.idle_thrust >= 1.0:
            raise ValueError('idle_thrust must be below 1 (the vehicle would climb at idle)')

    @classmethod
    def from_dict(cls, d: dict | None) -> 'DynamicsParams':
        d = dict(d or {})
        known = {f.name for f in fields(cls)}
        unknown = set(d) - known
        if unknown:
            raise ValueError(f'unknown dynamics parameters: {", ".join(sorted(unknown))}')
        return cls(**{k: float(v) for k, v in d.items()})


@dataclass
class ControlCommand:
    """What the flight mode asks of the position controller, per axis (NED).

    An axis is position-controlled when ``pos[i]`` is set (``vel[i]`` is then a
    feed-forward), velocity-controlled when only ``vel[i]`` is set, and
    acceleration-controlled when only ``acc[i]`` is set; an axis with nothing set holds
    zero velocity. ``motors`` False means no thrust at all (disarmed or spooling up).

    Attributes:
        pos: position setpoint [m].
        vel: velocity setpoint / feed-forward [m/s].
        acc: acceleration feed-forward [m/s^2].
        yaw: heading setpoint [rad] (None = keep), ``yaw_rate`` [rad/s] alternatively.
        z_vel_max_dn: override of the descent limit, e.g. MPC_LAND_SPEED [m/s].
        xy_vel_max: override of the horizontal limit (<= the vehicle's) [m/s].
    """

    motors: bool = True
    pos: OptVec = (None, None, None)
    vel: OptVec = (None, None, None)
    acc: OptVec = (None, None, None)
    yaw: Optional[float] = None
    yaw_rate: Optional[float] = None
    z_vel_max_dn: Optional[float] = None
    xy_vel_max: Optional[float] = None

    def shifted(self, offset: Sequence[float]) -> 'ControlCommand':
        """The same command with position setpoints moved by ``offset`` [m].

        Used to turn setpoints given in the (biased) estimator frame into the true frame.
        """
        pos = tuple(None if p is None else p + float(o) for p, o in zip(self.pos, offset))
        return ControlCommand(self.motors, pos, self.vel, self.acc, self.yaw, self.yaw_rate,
                              self.z_vel_max_dn, self.xy_vel_max)


@dataclass(slots=True)   # slots: one is made and read several times per physics step
class VehicleState:
    """True kinematic state, NED [m], [m/s], [m/s^2], [rad], [rad/s]."""

    pos: Vec = (0.0, 0.0, 0.0)
    vel: Vec = (0.0, 0.0, 0.0)
    acc: Vec = (0.0, 0.0, 0.0)
    roll: float = 0.0
    pitch: float = 0.0
    yaw: float = 0.0
    rates: Vec = (0.0, 0.0, 0.0)
    on_ground: bool = True
    thrust: float = 0.0            #: specific thrust / g [-]
    v_sp: OptVec = field(default=(None, None, None))

    @property
    def quaternion(self) -> tuple[float, float, float, float]:
        """Attitude of the FRD body in NED, (w, x, y, z)."""
        return quat_from_euler(self.roll, self.pitch, self.yaw)


def _clamp(v: float, lo: float, hi: float) -> float:
    return lo if v < lo else hi if v > hi else v


def _vel_setpoint(pos_sp: Optional[float], vel_sp: Optional[float], acc_sp: Optional[float],
                  pos: float, gain: float) -> Optional[float]:
    """One axis' velocity setpoint [m/s] before the limits: position P [1/s] plus the
    velocity feed-forward, else the velocity setpoint, else 0 (hold still) unless only an
    acceleration is commanded (None)."""
    if pos_sp is not None:
        return gain * (pos_sp - pos) + (vel_sp or 0.0)
    if vel_sp is not None:
        return vel_sp
    return 0.0 if acc_sp is None else None


class Quadrotor:
    """Point-mass multicopter under PX4-like position control.

    Args:
        params: limits and gains.
        pos: initial position, NED [m] (z = 0 is on the ground).
        yaw: initial heading, NED [rad].
    """

    def __init__(self, params: DynamicsParams | None = None, pos: Sequence[float] = (0, 0, 0),
                 yaw: float = 0.0):
        self.p = params or DynamicsParams()
        x, y, z = (float(v) for v in pos)
        z = min(z, 0.0)  # never start below the floor
        self.s = VehicleState(pos=(x, y, z), yaw=wrap_pi(float(yaw)), on_ground=z >= 0.0)
        # Commanded (jerk-limited) acceleration, the controller's internal state.
        self._a_cmd: Vec = (0.0, 0.0, 0.0)
        # tan(tilt_max_deg) for the parameter value it was computed from (see _tilt_tan).
        self._tilt_deg = math.nan
        self._tilt_tan_v = math.nan

    @property
    def state(self) -> VehicleState:
        return self.s

    # -- controller --------------------------------------------------------------
    def _acc_setpoint(self, cmd: ControlCommand) -> Vec:
        p, s = self.p, self.s
        kp_xy, kp_z = p.xy_p, p.z_p
        cp, cv, ca = cmd.pos, cmd.vel, cmd.acc
        x, y, z = s.pos
        vx = _vel_setpoint(cp[0], cv[0], ca[0], x, kp_xy)
        vy = _vel_setpoint(cp[1], cv[1], ca[1], y, kp_xy)
        vz = _vel_setpoint(cp[2], cv[2], ca[2], z, kp_z)
        # Velocity limits: horizontal norm, then the asymmetric vertical limit.
        vxy_max = p.xy_vel_max if cmd.xy_vel_max is None else min(p.xy_vel_max, cmd.xy_vel_max)
        if vx is not None and vy is not None:
            n = math.hypot(vx, vy)
            if n > vxy_max:
                vx, vy = vx * vxy_max / n, vy * vxy_max / n
        else:
            if vx is not None:
                vx = _clamp(vx, -vxy_max, vxy_max)
            if vy is not None:
                vy = _clamp(vy, -vxy_max, vxy_max)
        if vz is not None:
            dn = p.z_vel_max_dn if cmd.z_vel_max_dn is None else min(p.z_vel_max_dn,
                                                                    cmd.z_vel_max_dn)
            vz = _clamp(vz, -p.z_vel_max_up, dn)
        s.v_sp = (vx, vy, vz)
        # Velocity P plus the acceleration feed-forward (alone where no velocity is set).
        kv_xy = p.xy_vel_p
        ex, ey, ez = s.vel
        fx, fy, fz = ca[0] or 0.0, ca[1] or 0.0, ca[2] or 0.0
        ax = fx if vx is None else kv_xy * (vx - ex) + fx
        ay = fy if vy is None else kv_xy * (vy - ey) + fy
        az = fz if vz is None else p.z_vel_p * (vz - ez) + fz
        n = math.hypot(ax, ay)
        if n > p.acc_hor_max:
            ax, ay = ax * p.acc_hor_max / n, ay * p.acc_hor_max / n
        return (ax, ay, _clamp(az, -p.acc_up_max, p.acc_down_max))

    def _slew(self, target: Vec, dt: float) -> Vec:
        """Jerk limit: move the commanded acceleration towards ``target``."""
        cx, cy, cz = self._a_cmd
        dx, dy, dz = target[0] - cx, target[1] - cy, target[2] - cz
        n = math.sqrt(dx * dx + dy * dy + dz * dz)
        lim = self.p.jerk_max * dt
        if n > lim:
            dx, dy, dz = dx * lim / n, dy * lim / n, dz * lim / n
        return (cx + dx, cy + dy, cz + dz)

    def _tilt_tan(self) -> float:
        """tan(MPC_TILTMAX_AIR) [-], recomputed only when the parameter changes."""
        deg = self.p.tilt_max_deg
        if deg != self._tilt_deg:
            self._tilt_deg, self._tilt_tan_v = deg, math.tan(math.radians(deg))
        return self._tilt_tan_v

    # -- physics -----------------------------------------------------------------
    def step(self, dt: float, cmd: ControlCommand | None) -> VehicleState:
        """Advance by ``dt`` [s] under ``cmd`` (None = motors off)."""
        if not (dt > 0.0 and math.isfinite(dt)):
            raise ValueError(f'dt must be > 0, got {dt}')
        p, s = self.p, self.s
        g = GRAVITY
        motors = cmd is not None and cmd.motors
        if not motors:
            self._a_cmd = (0.0, 0.0, 0.0)
            fx = fy = fz = 0.0  # specific force of the rotors (NED)
            thrust = 0.0
        else:
            a = self._a_cmd = self._slew(self._acc_setpoint(cmd), dt)
            # Specific force the rotors must produce: a = f + g  ->  f = a - g.
            fx, fy, fz = a[0], a[1], a[2] - g
            # Tilt limit (keep the vertical part, shrink the horizontal part).
            tmax = self._tilt_tan()
            fh = math.hypot(fx, fy)
            if fz < 0.0 and fh > -fz * tmax:
                k = -fz * tmax / fh
                fx, fy = fx * k, fy * k
            # Thrust bounds: idle .. thrust_to_weight * g, along the body z axis.
            n = math.sqrt(fx * fx + fy * fy + fz * fz)
            lo, hi = p.idle_thrust * g, p.thrust_to_weight * g
            if fz >= 0.0 or n < lo:
                # Cannot push down: idle thrust straight up.
                fx, fy, fz, n = 0.0, 0.0, -lo, lo
            elif n > hi:
                fx, fy, fz, n = fx * hi / n, fy * hi / n, fz * hi / n, hi
            thrust = n / g
        ax, ay, az = fx, fy, fz + g
        vx, vy, vz = s.vel
        vx, vy, vz = vx + ax * dt, vy + ay * dt, vz + az * dt
        x, y, z = s.pos
        x, y, z = x + vx * dt, y + vy * dt, z + vz * dt
        on_ground = False
        if z >= 0.0:
            # Ground contact: the floor carries the weight; friction stops sliding.
            z = 0.0
            if vz > 0.0:
                vz = 0.0
            if az >= 0.0:
                on_ground = True
                vx = vy = 0.0
                ax = ay = az = 0.0
        # Attitude follows the thrust direction (perfect attitude loop), yaw its own P loop.
        yaw = s.yaw
        yaw_rate = 0.0
        if motors and not on_ground:
            rmax = math.radians(p.yaw_rate_max_deg)
            if cmd.yaw is not None:
                yaw_rate = _clamp(p.yaw_p * wrap_pi(cmd.yaw - yaw), -rmax, rmax)
            elif cmd.yaw_rate is not None:
                yaw_rate = _clamp(cmd.yaw_rate, -rmax, rmax)
            yaw = wrap_pi(yaw + yaw_rate * dt)
        if thrust > 0.0 and not on_ground:
            # Rotate the thrust direction into the heading frame to read roll/pitch.
            cy, sy = math.cos(yaw), math.sin(yaw)
            fxb = cy * fx + sy * fy
            fyb = -sy * fx + cy * fy
            # FRD body: thrust along -z_b; forward acceleration needs nose-down pitch.
            pitch = math.atan2(-fxb, -fz)
            roll = math.atan2(fyb, math.hypot(fz, fxb))
        else:
            roll = pitch = 0.0
        # Positional: a new state per step (callers keep the old ones), built cheaply.
        self.s = VehicleState((x, y, z), (vx, vy, vz), (ax, ay, az), roll, pitch, yaw,
                              ((roll - s.roll) / dt, (pitch - s.pitch) / dt, yaw_rate),
                              on_ground, thrust, s.v_sp)
        return self.s
