"""PX4 offboard state machine (pure: no sockets, no rclpy).

Given a snapshot of the vehicle (from :mod:`fm_planner_exec.mavlink_link`, converted to
the map frame) and the time, :meth:`OffboardController.step` decides which setpoint to
stream (or none) and which command to send next. The order is PX4's documented one:

    own HEARTBEAT (the link) -> wait for a position estimate -> stream hold setpoints for
    ``pre_stream_time`` -> DO_SET_MODE OFFBOARD (ACK + heartbeat shows OFFBOARD) -> ARM
    (ACK + armed bit) -> climb to the takeoff altitude -> follow the path -> NAV_LAND at
    the goal (or hold there).

Every command's ACK is checked with retries; a refusal ends in ERROR with the ACK result
and the vehicle's latest STATUSTEXT as the reason. Once the vehicle is in OFFBOARD under
our control the stream never pauses; if the pilot or a failsafe takes the vehicle out of
OFFBOARD (or disarms it) the controller stops commanding at once (no setpoints, no
commands) and goes ABORTED: it never fights the pilot.

Altitudes are relative to the ground measured at arming: PX4's z estimate on the ground
is biased (SITL: -0.58..+0.71 m from boot to boot), so the controller takes the
estimate's z when it sends ARM as the ground (``config.ground_z`` in the map) and keeps
the difference in :attr:`OffboardController.ground_offset`, which the node's
:class:`~fm_planner_exec.local_frame.LocalFrame` subtracts from every z it reads and adds
to every z it sends. Takeoff completes only when the vehicle is really up: within
``takeoff_tolerance`` of the takeoff height above that ground, climbing or sinking
slower than ``takeoff_max_vertical_speed``, and (when PX4 reports it) in the air.

A landing (ours, the pilot's, a failsafe's) ends the flight: with ``auto_start`` a path
starts a flight by itself only when it is a plan for a new goal (its last pose farther
than ``new_goal_distance`` from the goal of the flight that ended or was taken over) and
was published after this controller started (a latched path left over from before a
restart is not an order to fly). ``request_start`` always flies the current path.

All times are seconds on one clock (the caller's), positions map ENU [m], yaw ENU [rad].
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field, replace as dc_replace
from typing import Mapping, Optional, Sequence

from . import px4
from .follower import FollowerConfig, PathFollower
from .safety import Geofence, PathRejected, RejectReason, validate_path
from .safety_monitor import Decision, SafetyMonitor, stopping_distance


class State(enum.IntEnum):
    """Executor states; values equal fm_planner_msgs/ExecutorState.STATE_*."""

    IDLE = 0
    CONNECTING = 1
    PRE_STREAM = 2
    ARMING = 3
    TAKEOFF = 4
    FOLLOWING = 5
    HOLDING = 6
    LANDING = 7
    LANDED = 8
    ABORTED = 9
    LINK_LOST = 10
    ERROR = 11


@dataclass(frozen=True)
class Ack:
    """A COMMAND_ACK as received: ``time`` is the receive time [s]."""

    command: int
    result: int
    time: float


@dataclass(frozen=True)
class StatusText:
    time: float
    severity: int
    text: str


@dataclass(frozen=True)
class VehicleSnapshot:
    """What the controller knows about the vehicle at one instant.

    Attributes:
        heartbeat_time: receive time of the vehicle's last HEARTBEAT [s] (None: never).
        custom_mode: PX4 custom_mode of that heartbeat.
        armed: armed bit of that heartbeat.
        landed_state: EXTENDED_SYS_STATE.landed_state (0 = unknown / not sent).
        position: latest position estimate, map ENU [m] (None: no valid estimate yet).
        position_time: receive time of ``position`` [s].
        yaw: heading, ENU [rad] (None: unknown).
        velocity: velocity estimate with ``position``, map ENU [m/s] (None: unknown).
        acks: the latest ACK per command id.
        statustexts: recent STATUSTEXTs, oldest first.
    """

    heartbeat_time: Optional[float] = None
    custom_mode: Optional[int] = None
    armed: bool = False
    landed_state: int = px4.LANDED_UNDEFINED
    position: Optional[tuple[float, float, float]] = None
    position_time: Optional[float] = None
    yaw: Optional[float] = None
    acks: Mapping[int, Ack] = field(default_factory=dict)
    statustexts: Sequence[StatusText] = ()
    velocity: Optional[tuple[float, float, float]] = None


@dataclass(frozen=True)
class Setpoint:
    """Position (+ optional velocity feed-forward) and yaw setpoint, map ENU."""

    position: tuple[float, float, float]
    yaw: float
    velocity: Optional[tuple[float, float, float]] = None


@dataclass(frozen=True)
class Command:
    """A COMMAND_LONG to send: ``params`` are param1..param7."""

    command: int
    params: tuple[float, float, float, float, float, float, float]
    label: str


def cmd_set_offboard() -> Command:
    return Command(px4.CMD_DO_SET_MODE,
                   (1.0, float(px4.MAIN_OFFBOARD), 0.0, 0.0, 0.0, 0.0, 0.0), 'DO_SET_MODE OFFBOARD')


def cmd_arm() -> Command:
    return Command(px4.CMD_COMPONENT_ARM_DISARM, (1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0), 'ARM')


def cmd_land() -> Command:
    # NaN yaw/lat/lon/alt: land where the vehicle is, keep heading (PX4 semantics).
    nan = math.nan
    return Command(px4.CMD_NAV_LAND, (0.0, 0.0, 0.0, nan, nan, nan, nan), 'NAV_LAND')


@dataclass(frozen=True)
class OffboardConfig:
    """Controller settings; times [s], distances [m].

    ``takeoff_altitude`` <= 0 means "the path's first z" (0.5 m without a path).
    ``ground_z``: map height of the ground the vehicle arms on [m] (the local origin's
    z; the estimate's z at arming is taken to be this height).
    ``takeoff_max_vertical_speed`` [m/s]: takeoff is complete only below this climb rate.
    ``new_goal_distance``: a path whose goal is within this horizontal distance [m] of
    the goal of a flight that ended (landed, aborted, failed) or was taken over by
    someone else is a replan for that goal and does not start a flight by itself.
    """

    follower: FollowerConfig = field(default_factory=FollowerConfig)
    geofence: Geofence = field(default_factory=Geofence)
    frame_id: str = 'map'
    takeoff_altitude: float = 0.0
    land_at_goal: bool = True
    auto_start: bool = True
    link_timeout: float = 2.5
    pre_stream_time: float = 1.0
    ack_timeout: float = 1.0
    retry_interval: float = 1.0
    max_attempts: int = 3
    mode_confirm_timeout: float = 3.0
    arm_confirm_timeout: float = 3.0
    takeoff_tolerance: float = 0.15
    takeoff_timeout: float = 30.0
    position_timeout: float = 1.0
    setpoint_period: float = 0.05
    #: A hold with no safe path longer than this ends the mission: land [s].
    max_hold_time: float = 60.0
    #: Holding without a safe path, the vehicle yaws at this rate [rad/s] ...
    look_yaw_rate: float = 0.3
    #: ... this far either side of its heading [rad] (the camera looks for a gap).
    look_yaw_range: float = math.pi / 2.0
    new_goal_distance: float = 0.5
    ground_z: float = 0.0
    takeoff_max_vertical_speed: float = 0.2
    #: The takeoff's height setpoint rises at this rate [m/s] (a step to the full height
    #: lets PX4 climb at its own 1.5-3 m/s and drift sideways while it does).
    climb_speed: float = 0.5
    #: Takeoff is complete only this close to the lift-off point horizontally [m].
    takeoff_xy_tolerance: float = 0.3
    #: Landing: the vehicle first descends under offboard control, holding its landing
    #: point, at this rate [m/s] ...
    land_descent_speed: float = 0.4
    #: ... to this height above the ground [m], settles, and then hands over to PX4's
    #: NAV_LAND (whose descent does not hold the point as tightly). 0: NAV_LAND at once.
    land_handover_height: float = 0.3
    #: ... once within this of the landing point horizontally [m] (PX4's NAV_LAND lands
    #: where the vehicle is), or after ``land_settle_timeout`` [s] there anyway.
    land_xy_tolerance: float = 0.15
    land_settle_timeout: float = 10.0
    #: 'handover' (the above) or 'touchdown': descend under offboard control all the way
    #: to the ground over the landing point (PX4's AUTO.LAND drifted 0.4-0.7 m sideways
    #: even from 0.3 m on SIH, measured) and send NAV_LAND once PX4's land detector
    #: reports the vehicle on the ground (it then disarms); 'touchdown' ignores
    #: ``land_handover_height``.
    land_mode: str = 'handover'
    #: The vehicle counts as outside the geofence when its position is this far outside
    #: the (body-shrunk) fence horizontally or above it [m]: it then stops following and
    #: holds at the nearest point inside (the floor is not checked: a ground estimate
    #: reads a little below it).
    fence_breach_margin: float = 0.2
    #: A command answered TEMPORARILY_REJECTED (PX4 not ready yet) is retried every
    #: ``retry_interval`` for this long [s] before the refusal is final.
    ready_timeout: float = 30.0

    def __post_init__(self):
        for name in ('climb_speed', 'takeoff_xy_tolerance', 'land_descent_speed',
                     'land_xy_tolerance', 'land_settle_timeout',
                     'ready_timeout',
                     'new_goal_distance', 'takeoff_max_vertical_speed', 'link_timeout', 'pre_stream_time', 'ack_timeout', 'retry_interval',
                     'mode_confirm_timeout', 'arm_confirm_timeout', 'takeoff_tolerance',
                     'takeoff_timeout', 'position_timeout', 'setpoint_period',
                     'max_hold_time', 'look_yaw_rate', 'look_yaw_range'):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0.0):
                raise ValueError(f'{name} must be finite and > 0, got {v}')
        if self.max_attempts < 1:
            raise ValueError('max_attempts must be >= 1')
        if not math.isfinite(self.takeoff_altitude):
            raise ValueError('takeoff_altitude must be finite')
        if not math.isfinite(self.ground_z):
            raise ValueError('ground_z must be finite')
        if self.land_mode not in ('handover', 'touchdown'):
            raise ValueError(f"land_mode must be 'handover' or 'touchdown', got "
                             f'{self.land_mode!r}')
        for name in ('land_handover_height', 'fence_breach_margin'):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0.0):
                raise ValueError(f'{name} must be finite and >= 0, got {v}')


@dataclass(frozen=True)
class Output:
    """One step's decision.

    Attributes:
        setpoint: what to stream now (None: stream nothing).
        commands: COMMAND_LONGs to send now.
        logs: (level, text) lines for the node's logger; level is 'info'|'warn'|'error'.
        changed: the state changed during this step.
        speed_bound: the safety monitor's speed bound while following [m/s] (NaN: not
            following or no monitor; capped at the follower's max_speed).
        hold_reason: why the vehicle holds without a safe path ('' otherwise); kept
            through the landing that a too-long hold ends in.
        gave_up: the hold lasted longer than ``max_hold_time``: the vehicle lands.
    """

    state: State
    detail: str
    setpoint: Optional[Setpoint]
    commands: tuple[Command, ...] = ()
    logs: tuple[tuple[str, str], ...] = ()
    changed: bool = False
    waypoint_index: int = -1
    distance_to_goal: float = math.nan
    speed_bound: float = math.nan
    hold_reason: str = ''
    gave_up: bool = False


class _Pending:
    """A command in flight: when sent, how often, what answered it."""

    def __init__(self, command: Command, now: float):
        self.command = command
        self.first_sent = now
        self.sent = now
        self.attempts = 1
        self.accepted_at: Optional[float] = None
        self.last_result: Optional[int] = None


#: States in which the controller has the vehicle in OFFBOARD and must stream.
_FLYING = (State.TAKEOFF, State.FOLLOWING, State.HOLDING)

#: A new path that starts farther than this from the flying vehicle [m] (planned from
#: where it was while it kept moving: braking, a slow planner) is flown from where the
#: vehicle is: its position is prepended, so the way onto the path is checked and
#: monitored like the rest of it. Joining the path at its nearest point instead once cut
#: an obstacle's corner (safety benchmark, random_30022: 1 mm contact).
JOIN_TOLERANCE = 0.3


class OffboardController:
    """The executor's decision logic; see the module docstring."""

    def __init__(self, config: OffboardConfig | None = None,
                 monitor: SafetyMonitor | None = None):
        """``monitor``: the safety monitor that checks new paths and the path ahead
        (None: none, as in the pure state-machine tests)."""
        self.config = config or OffboardConfig()
        self.monitor = monitor
        self.state = State.CONNECTING
        self.detail = 'waiting for the vehicle heartbeat'
        self.path: Optional[list[tuple[float, float, float]]] = None
        self.follower: Optional[PathFollower] = None
        self._path_new = False
        self._path_stamp: Optional[float] = None
        self._start_requested = False
        self._land_requested = False
        self._in_control = False
        self._born: Optional[float] = None          # first step's time [s]
        self._flight_goal: Optional[tuple[float, float, float]] = None
        self._done_goal: Optional[tuple[float, float, float]] = None
        #: PX4's estimate of the ground's z minus its map height ``config.ground_z`` [m],
        #: measured at the last arming; the node's LocalFrame applies it to every z.
        self.ground_offset = 0.0
        self._ground_at_arm: Optional[float] = None
        self._state_since = 0.0
        self._pending: Optional[_Pending] = None
        self._step = ''            # sub-step inside ARMING / LANDING
        self._hold: Optional[Setpoint] = None
        self._takeoff_alt = 0.5
        #: Takeoff ramp: (start time [s], lift-off position [m]).
        self._climb: Optional[tuple] = None
        #: Offboard descent: (start time [s], start position [m], handover height [m]).
        self._lower: Optional[tuple] = None
        self._before_loss: Optional[State] = None
        self.detail_before_loss = ''
        self._logs: list[tuple[str, str]] = []
        self._changed = False
        self._last_out = None
        self._yaw = 0.0
        self._now = 0.0
        self._last_position: Optional[tuple[float, float, float]] = None
        self._last_velocity: Optional[tuple[float, float, float]] = None
        # Safety (see safety_monitor): threshold of the accepted path, fixed stop of a
        # braking hold, why we hold, since when, the look-around sweep.
        self._threshold: Optional[float] = None
        self._hold_stop: Optional[float] = None
        self._brake_stop: Optional[float] = None
        self._stalled_since: Optional[float] = None
        self.hold_reason = ''
        self._hold_since = 0.0
        self.gave_up = False
        self.speed_bound = math.nan
        self.decision = Decision()
        self._look_t0: Optional[float] = None
        self._look_yaw = 0.0

    # -- inputs -------------------------------------------------------------------------

    def set_path(self, points: Sequence[Sequence[float]], frame_id: str = 'map',
                 stamp: Optional[float] = None) -> None:
        """Offer a new path (map ENU [m]); it replaces the current one.

        ``stamp`` is when the planner published it, on the ``now`` clock of :meth:`step`
        [s] (None or <= 0: unknown); a path older than this controller never starts a
        flight by itself.

        Raises:
            PathRejected: the path fails validation; the vehicle then holds where it is.
        """
        try:
            path = validate_path(points, self.config.geofence, frame_id, self.config.frame_id)
            here = self._last_position
            if self.state in (State.FOLLOWING, State.HOLDING) and here is not None \
                    and math.dist(here, path[0]) > JOIN_TOLERANCE:
                self._log('info', f'path starts {math.dist(here, path[0]):.2f} m from the '
                                  'vehicle: flown from where the vehicle is')
                path = [tuple(float(v) for v in here)] + list(path)
            threshold = None
            if self.monitor is not None:
                threshold, why = self.monitor.check_new_path(path, self._last_position)
                if why:
                    raise PathRejected(RejectReason.UNSAFE, 'unsafe against the latest '
                                       'obstacles: ' + why)
        except PathRejected as e:
            # The planner's latest word is unusable: drop the old path too and hold.
            if e.reason == RejectReason.EMPTY and self.state not in (State.FOLLOWING,
                                                                     State.HOLDING):
                self._log('info', 'empty path (the planner has none): nothing to fly')
            else:
                self._log('error', f'path rejected, holding: {e}')
            self.path = None
            self._path_new = False
            if self.state == State.FOLLOWING:
                why = ('no safe path (the planner sent an empty path)'
                       if e.reason == RejectReason.EMPTY else 'path rejected: ' + str(e))
                self._enter_hold_here(why)
            elif self.state == State.HOLDING and e.reason == RejectReason.EMPTY \
                    and not self.hold_reason:
                self._start_hold_reason('no safe path (the planner sent an empty path)')
            raise
        self.path = path
        self._path_new = True
        self._threshold = threshold
        self._path_stamp = stamp if stamp is not None and stamp > 0.0 else None

    def request_start(self) -> None:
        """Arm and take off with the current path (what ``auto_start`` does by itself)."""
        self._start_requested = True

    def request_land(self) -> None:
        self._land_requested = True

    @property
    def in_control(self) -> bool:
        """True while the vehicle is in OFFBOARD under this controller."""
        return self._in_control

    # -- helpers ------------------------------------------------------------------------

    def _log(self, level: str, text: str) -> None:
        self._logs.append((level, text))

    def _set(self, state: State, detail: str, now: Optional[float] = None,
             level: str = 'info') -> None:
        if state != self.state or detail != self.detail:
            self._log(level, f'{state.name}: {detail}' if detail else state.name)
        if state != self.state:
            self._changed = True
            self._state_since = self._now if now is None else now
        self.state = state
        self.detail = detail

    def _statustext_since(self, v: VehicleSnapshot, t: float) -> str:
        # PX4 explains a refusal in one or two STATUSTEXTs right around its ACK.
        texts = [s.text for s in v.statustexts if s.time >= t - 0.05]
        return '; '.join(texts[-3:])

    def _hold_at(self, position: Sequence[float], yaw: Optional[float] = None) -> Setpoint:
        p = self.config.geofence.clamp(position)
        return Setpoint(p, self._yaw if yaw is None else yaw)

    def _enter_hold_here(self, detail: str) -> None:
        pos = self._last_position
        if self.state == State.FOLLOWING and self.follower is not None:
            # Brake along the path being flown (its carrot cannot pass the stop point)
            # rather than jump to a point: no overshoot, no turn towards anything.
            fol = self.follower
            v = self._speed()
            stop = min(max(fol.carrot, fol.progress),
                       fol.progress + stopping_distance(v, fol.config.max_accel,
                                                        fol.config.response_time))
            self._hold_stop = stop if self._hold_stop is None else min(stop, self._hold_stop)
            fol.set_stop(self._hold_stop)
        else:
            if pos is not None:
                self._hold = self._hold_at(pos)
            self.follower = None
        self._set(State.HOLDING, detail)
        self._start_hold_reason(detail)

    # -- safety -------------------------------------------------------------------------

    def _fence_breach(self) -> str:
        """Why the measured position is outside the geofence ('' when inside)."""
        p = self._last_position
        if p is None:
            return ''
        f, m = self.config.geofence, self.config.fence_breach_margin
        out = [f'{axis} {v:.2f} m outside [{lo:.2f}, {hi:.2f}]'
               for axis, v, lo, hi in (('x', p[0], *f.x), ('y', p[1], *f.y))
               if v < lo - m or v > hi + m]
        if p[2] > f.z[1] + m:
            out.append(f'z {p[2]:.2f} m above {f.z[1]:.2f}')
        return '; '.join(out)

    def _fence_hold(self, now: float) -> Optional[Setpoint]:
        """Outside the geofence: stop, hold at the nearest point inside (a new path from
        the planner, which starts there, resumes the flight)."""
        why = self._fence_breach()
        if not why:
            return None
        p = self._last_position
        if not self.hold_reason.startswith('geofence'):
            self._log('error', f'geofence breach: the vehicle is at ({p[0]:.2f}, {p[1]:.2f}, '
                               f'{p[2]:.2f}): {why}; holding inside the fence')
        self.follower = None
        self._hold_stop = None
        # 0.1 m inside: a replan starting where the vehicle then is passes validation.
        self._hold = Setpoint(self.config.geofence.shrunk(0.1).clamp(p), self._yaw)
        if self.state != State.HOLDING or not self.hold_reason.startswith('geofence'):
            self._set(State.HOLDING, f'geofence breach ({why}); holding inside', now)
            self._start_hold_reason(f'geofence breach: {why}')
        return self._hold

    def _speed(self) -> float:
        v = self._last_velocity
        return math.sqrt(sum(x * x for x in v)) if v is not None else 0.0

    def _start_hold_reason(self, reason: str) -> None:
        if not self.hold_reason:
            self._hold_since = self._now
            self._look_t0 = None
        self.hold_reason = reason

    def _clear_hold(self) -> None:
        self._stalled_since = None
        self.hold_reason = ''
        self._hold_stop = None
        self._brake_stop = None
        self._look_t0 = None

    def _safety(self, now: float) -> Optional[Decision]:
        """Run the monitor on the path ahead and set the follower's stop point."""
        fol = self.follower
        if self.monitor is None or fol is None:
            self.speed_bound = math.nan
            return None
        d = self.monitor.assess(now, fol.remaining(), self._last_velocity, self._threshold)
        stop = fol.progress + d.stop
        if d.brake_now:
            # Braking from the stopping distance: fix that point on the path, or it would
            # move on with the vehicle and never be reached.
            if self._brake_stop is not None:
                stop = min(stop, self._brake_stop)
            self._brake_stop = stop
        else:
            self._brake_stop = None
        if self._hold_stop is not None:
            # A hold point never moves on towards what made us stop.
            stop = min(stop, self._hold_stop)
        fol.set_stop(stop)
        self.decision = d
        self.speed_bound = min(self.monitor.speed_for(stop - fol.progress),
                               fol.config.max_speed)
        return d

    def _safety_stop(self, d: Decision) -> None:
        fol = self.follower
        self._hold_stop = fol.stop
        how = 'braking at the limit' if d.brake_now else 'braking'
        self._set(State.HOLDING, f'safety stop: {d.violation}; {how} to a hold '
                                 f'{fol.stop - fol.progress:.2f} m ahead', level='warn')
        self._start_hold_reason('safety stop: ' + d.violation)

    def safety_check(self, now: float) -> None:
        """Re-assess the path ahead now (call on every obstacle message): a violation
        puts the controller into a braking HOLD before the next setpoint goes out."""
        if self.follower is None or self.state not in (State.FOLLOWING, State.HOLDING):
            return
        d = self._safety(now)
        if d is not None and d.violation and self.state == State.FOLLOWING:
            self._safety_stop(d)

    def _look(self, now: float, yaw: float) -> float:
        """Yaw of the look-around sweep: a triangle of +-look_yaw_range about ``yaw``."""
        c = self.config
        if self._look_t0 is None:
            self._look_t0, self._look_yaw = now, yaw
        r, rate = c.look_yaw_range, c.look_yaw_rate
        u = ((now - self._look_t0) * rate) % (4.0 * r)
        off = u if u < r else (2.0 * r - u if u < 3.0 * r else u - 4.0 * r)
        return math.atan2(math.sin(self._look_yaw + off), math.cos(self._look_yaw + off))

    def _stalled(self, now: float, d: Optional[Decision], commands: list
                 ) -> Optional[Setpoint]:
        """Following but kept at a standstill (stale perception, nothing seen ahead)
        for longer than max_hold_time: a hold that never ends; land."""
        if d is None or self.speed_bound > 0.05 or self._speed() > 0.1:
            self._stalled_since = None
            return None
        if self._stalled_since is None:
            self._stalled_since = now
        if now - self._stalled_since <= self.config.max_hold_time:
            return None
        self.gave_up = True
        self.hold_reason = (f'stalled for {now - self._stalled_since:.0f} s (max_hold_time '
                            f'{self.config.max_hold_time:.0f} s): {d.reason}; landing')
        self._log('error', self.hold_reason)
        return self._begin_landing(now, commands)

    def _hold_too_long(self, now: float, commands: list) -> Optional[Setpoint]:
        if not self.hold_reason or now - self._hold_since <= self.config.max_hold_time:
            return None
        self.gave_up = True
        self.hold_reason = (f'no safe path for {now - self._hold_since:.0f} s '
                            f'(max_hold_time {self.config.max_hold_time:.0f} s): '
                            f'{self.hold_reason}; landing')
        self._log('error', self.hold_reason)
        return self._begin_landing(now, commands)

    def _send(self, cmd: Command, now: float, commands: list) -> None:
        self._pending = _Pending(cmd, now)
        commands.append(cmd)
        self._log('info', f'sending {cmd.label}')

    def _check_pending(self, v: VehicleSnapshot, now: float, commands: list) -> Optional[str]:
        """Advance the pending command; returns 'accepted', 'waiting' or a failure reason."""
        p = self._pending
        if p is None:
            return 'none'
        if p.accepted_at is not None:
            return 'accepted'
        ack = v.acks.get(p.command.command)
        if ack is not None and ack.time >= p.sent - 1e-9:
            if ack.result in (px4.RESULT_ACCEPTED,):
                p.accepted_at = ack.time
                return 'accepted'
            if ack.result == px4.RESULT_IN_PROGRESS:
                return 'waiting'
            p.last_result = ack.result
            why = self._statustext_since(v, p.sent)
            reason = (f'{p.command.label} refused: {px4.result_name(ack.result)}'
                      + (f' ("{why}")' if why else ''))
            # "Not now" (PX4 still booting, estimator not aligned): ask again until
            # ready_timeout rather than give up after max_attempts seconds.
            not_yet = (ack.result == px4.RESULT_TEMPORARILY_REJECTED
                       and now - p.first_sent < self.config.ready_timeout)
            if ack.result == px4.RESULT_UNSUPPORTED or (
                    p.attempts >= self.config.max_attempts and not not_yet):
                return reason + (f' after {p.attempts} attempts' if p.attempts > 1 else '')
            if now - ack.time >= self.config.retry_interval:
                self._log('warn', reason + '; retrying')
                p.attempts += 1
                p.sent = now
                commands.append(p.command)
            return 'waiting'
        if now - p.sent >= self.config.ack_timeout:
            # A lost answer to a retry after "not now" is still "not now" (a loaded PX4
            # SITL's ACK came late: the executor gave up 3 s into a 30 s ready_timeout).
            not_yet = (p.last_result == px4.RESULT_TEMPORARILY_REJECTED
                       and now - p.first_sent < self.config.ready_timeout)
            if p.attempts >= self.config.max_attempts and not not_yet:
                last = (f' (last answer {px4.result_name(p.last_result)})'
                        if p.last_result is not None else '')
                why = self._statustext_since(v, p.first_sent)
                return (f'no ACK for {p.command.label} after {p.attempts} attempts' + last
                        + (f' ("{why}")' if why else ''))
            self._log('warn', f'no ACK for {p.command.label} within '
                              f'{self.config.ack_timeout:.1f} s; resending')
            p.attempts += 1
            p.sent = now
            commands.append(p.command)
        return 'waiting'

    @staticmethod
    def _beat_since(v: VehicleSnapshot, t: float) -> bool:
        """A heartbeat newer than ``t`` [s] (so its mode/armed bits reflect our command)."""
        return v.heartbeat_time is not None and v.heartbeat_time >= t

    def _fail(self, reason: str) -> None:
        self._pending = None
        self._end_flight()
        self._set(State.ERROR, reason, level='error')

    def _abort(self, reason: str) -> None:
        self._in_control = False
        self._pending = None
        self.follower = None
        self._end_flight()
        self._set(State.ABORTED, reason + '; stopped commanding', level='warn')

    def _end_flight(self) -> None:
        """The flight attempt is over: its goal is done (only a new goal auto-starts)."""
        if self._flight_goal is not None:
            self._done_goal = self._flight_goal
        self._flight_goal = None

    def _takeoff_altitude(self) -> float:
        if self.config.takeoff_altitude > 0.0:
            return self.config.takeoff_altitude
        if self.path:
            return max(self.path[0][2], 0.3)
        return 0.5

    # -- the step -----------------------------------------------------------------------

    def step(self, now: float, v: VehicleSnapshot) -> Output:
        """Decide the setpoint and commands for time ``now`` [s]."""
        self._now = now
        if self._born is None:
            self._born = now
        commands: list[Command] = []
        c = self.config

        fresh_pos = (v.position is not None and v.position_time is not None
                     and now - v.position_time <= c.position_timeout
                     and all(math.isfinite(x) for x in v.position))
        if fresh_pos:
            self._last_position = tuple(float(x) for x in v.position)
            vel = v.velocity
            self._last_velocity = (tuple(float(x) for x in vel) if vel is not None
                                   and all(math.isfinite(x) for x in vel) else None)
            if self.monitor is not None and v.yaw is not None:
                self.monitor.add_pose(v.position_time, self._last_position, v.yaw)
        if v.yaw is not None and math.isfinite(v.yaw) and self.state not in _FLYING:
            self._yaw = v.yaw
        link_ok = v.heartbeat_time is not None and now - v.heartbeat_time <= c.link_timeout
        offboard = px4.is_offboard(v.custom_mode)

        # Link loss overrides everything; keep holding if we were in control.
        if not link_ok:
            if self.state not in (State.LINK_LOST, State.CONNECTING):
                self._before_loss = self.state
                self.detail_before_loss = self.detail
                self._pending = None
                if self._in_control and self._last_position is not None:
                    # Hover where the vehicle was last seen: if only our downlink died,
                    # PX4 keeps receiving a harmless hold instead of triggering failsafe.
                    self._hold = self._hold_at(self._last_position, self._yaw)
                age = 'never' if v.heartbeat_time is None else f'{now - v.heartbeat_time:.1f} s ago'
                self._set(State.LINK_LOST, f'no heartbeat from the vehicle (last {age})',
                          level='error')
            sp = self._hold if self._in_control else None
            return self._output(sp, commands)
        if self.state == State.LINK_LOST:
            self._recover_link(v, offboard)

        handler = getattr(self, f'_on_{self.state.name.lower()}')
        sp = handler(now, v, fresh_pos, offboard, commands)
        return self._output(sp, commands)

    def _output(self, sp: Optional[Setpoint], commands: list) -> Output:
        idx, dist = -1, math.nan
        if self.follower is not None and self._last_out is not None:
            idx = self._last_out.waypoint_index
            dist = self._last_out.distance_to_goal
        out = Output(self.state, self.detail, sp, tuple(commands), tuple(self._logs),
                     self._changed, idx, dist,
                     self.speed_bound if self.state == State.FOLLOWING else math.nan,
                     self.hold_reason, self.gave_up)
        # Logs and changes made between steps (set_path, safety_check) go out with the
        # next step's output.
        self._logs = []
        self._changed = False
        return out

    def _recover_link(self, v: VehicleSnapshot, offboard: bool) -> None:
        prev = self._before_loss or State.IDLE
        if self._in_control:
            if v.armed and offboard:
                if prev == State.FOLLOWING and self.path:
                    self._path_new = True      # re-project onto the path from here
                    self._set(State.HOLDING, 'link recovered; resuming the path')
                elif prev in _FLYING:
                    self._set(prev, 'link recovered')
                elif prev == State.LANDING and self._step == 'lower':
                    # Carry on down from where the vehicle is now.
                    self._begin_landing(self._now, [], at=self._lower[1])
                else:
                    self._set(State.HOLDING, 'link recovered; holding')
                return
            if v.armed:
                self._abort(f'link recovered but the vehicle is in {px4.mode_name(v.custom_mode)}'
                            ' (pilot or failsafe took over)')
                return
            self._in_control = False
            if prev == State.LANDING:
                self._end_flight()
                self._set(State.LANDED, 'link recovered; vehicle landed and disarmed')
            else:
                self._abort('link recovered but the vehicle is disarmed')
            return
        if prev == State.LANDING:
            # PX4 was landing by itself (AUTO.LAND): keep watching for touchdown.
            self._set(State.LANDING, 'link recovered; waiting for touchdown')
            return
        if prev in (State.LANDED, State.ABORTED, State.ERROR):
            self._set(prev, f'link recovered; {self.detail_before_loss}')
            return
        if prev in (State.PRE_STREAM, State.ARMING) and self.path:
            # Lost before takeoff: start over once reconnected (the offer still stands).
            self._start_requested = True
        self._set(State.CONNECTING, 'link recovered; waiting for a position estimate')

    # Each handler returns the setpoint to stream (or None).

    def _on_connecting(self, now, v, fresh_pos, offboard, commands):
        if not fresh_pos:
            self._set(State.CONNECTING, 'heartbeat received; waiting for a position estimate')
            return None
        self._set(State.IDLE, 'vehicle connected; waiting for a path')
        return self._on_idle(now, v, fresh_pos, offboard, commands)

    def _wants_start(self) -> bool:
        if not self.path:
            return False
        if self._start_requested:
            return True
        return self.config.auto_start and self._path_new and self._may_start_by_itself()

    def _may_start_by_itself(self) -> bool:
        """Whether the new path is an order to fly (else it is consumed, with a log)."""
        why = ''
        goal = self.path[-1]
        if self._path_stamp is not None and self._born is not None \
                and self._path_stamp < self._born:
            why = (f'it was published {self._born - self._path_stamp:.1f} s before the '
                   'executor started (left over from an earlier run)')
        elif self._done_goal is not None and math.dist(
                goal[:2], self._done_goal[:2]) <= self.config.new_goal_distance:
            why = (f'its goal ({goal[0]:.2f}, {goal[1]:.2f}) is the goal of the flight '
                   'that ended (a landing ends the flight)')
        if not why:
            return True
        self._path_new = False
        self._log('warn', f'path not started: {why}; call start (or send a new goal) to fly')
        return False

    def _abandon_offer(self) -> None:
        """Someone else flies the vehicle: the offered path's goal is theirs to finish."""
        if self.path:
            self._done_goal = self.path[-1]

    def _on_idle(self, now, v, fresh_pos, offboard, commands):
        if not fresh_pos:
            self._set(State.CONNECTING, 'position estimate lost; waiting for it')
            return None
        if self._start_requested and not self.path:
            self._start_requested = False
            self._log('warn', 'start requested without a path; ignored')
        if self._wants_start():
            if v.armed and not px4.is_offboard(v.custom_mode) and not self._start_requested:
                # Someone is flying it in another mode: a path alone must not take over.
                if self._path_new:
                    self._log('warn', f'path not started: the vehicle is armed in '
                                      f'{px4.mode_name(v.custom_mode)}; call start to take over')
                    self._abandon_offer()
                self._path_new = False
                return None
            return self._begin(now, v)
        return None

    def _begin(self, now, v):
        # The offer is consumed: a refusal later must not relaunch by itself.
        self._start_requested = False
        self._path_new = False
        self._land_requested = False
        self._clear_hold()
        self.gave_up = False
        self._flight_goal = self.path[-1]
        self._takeoff_alt = self._takeoff_altitude()
        # Hold exactly where the vehicle is (not clamped into the fence): a ground
        # estimate a little below the fence floor must not make it lift off on arming.
        self._hold = Setpoint(tuple(self._last_position), self._yaw)
        self._pending = None
        self._set(State.PRE_STREAM, 'streaming hold setpoints for '
                  f'{self.config.pre_stream_time:.1f} s before OFFBOARD', now)
        return self._hold

    def _on_pre_stream(self, now, v, fresh_pos, offboard, commands):
        if now - self._state_since >= self.config.pre_stream_time:
            self._step = 'mode'
            self._set(State.ARMING, 'switching to OFFBOARD', now)
            self._send(cmd_set_offboard(), now, commands)
        return self._hold

    def _on_arming(self, now, v, fresh_pos, offboard, commands):
        c = self.config
        if self._step == 'mode':
            if offboard and self._beat_since(v, self._pending.first_sent):
                # The heartbeat shows OFFBOARD: ours now (an ACK may still be on its way).
                self._in_control = True
                self._pending = None
                if v.armed and v.landed_state == px4.LANDED_IN_AIR and self.path:
                    # Already flying (e.g. the executor restarted): no takeoff, follow.
                    return self._start_following(now, v)
                if v.armed:
                    if v.landed_state != px4.LANDED_IN_AIR:
                        self._ground_at_arm = self._last_position[2]
                    return self._start_climb(now, v)
                self._step = 'arm'
                self._ground_at_arm = self._last_position[2]
                self._set(State.ARMING, 'OFFBOARD confirmed; arming')
                self._send(cmd_arm(), now, commands)
                return self._hold
            res = self._check_pending(v, now, commands)
            if res == 'accepted':
                if now - self._pending.accepted_at > c.mode_confirm_timeout:
                    self._fail('DO_SET_MODE OFFBOARD accepted but the heartbeat still shows '
                               f'{px4.mode_name(v.custom_mode)} after '
                               f'{c.mode_confirm_timeout:.1f} s')
                    return None
            elif res != 'waiting':
                self._fail(res)
                return None
            return self._hold
        # arming
        if not offboard:
            self._abort(f'vehicle left OFFBOARD for {px4.mode_name(v.custom_mode)} while arming')
            return None
        if v.armed and self._beat_since(v, self._pending.first_sent):
            self._pending = None
            return self._start_climb(now, v)
        res = self._check_pending(v, now, commands)
        if res == 'accepted':
            if now - self._pending.accepted_at > c.arm_confirm_timeout:
                self._fail(f'ARM accepted but the vehicle is not armed after '
                           f'{c.arm_confirm_timeout:.1f} s')
                return None
        elif res != 'waiting':
            self._fail(res)
            return None
        return self._hold

    def _start_climb(self, now, v):
        if self._ground_at_arm is not None:
            # From now on z is relative to the ground just measured (in this frame too).
            d = self._ground_at_arm - self.config.ground_z
            self._ground_at_arm = None
            self.ground_offset += d
            p = self._last_position
            self._last_position = (p[0], p[1], p[2] - d)
            if abs(d) > 0.05:
                self._log('info', f'ground measured at arming: the estimate reads '
                                  f'{d:+.2f} m off; altitudes are relative to it')
        p = self._last_position
        self._climb = (now, p)
        self._hold = self._hold_at(p)
        self._set(State.TAKEOFF, f'armed; climbing to {self._takeoff_alt:.2f} m', now)
        return self._hold

    def _climb_setpoint(self, now) -> Setpoint:
        """The takeoff hold: above the lift-off point, height rising at ``climb_speed``."""
        t0, p = self._climb
        z = p[2] + self.config.climb_speed * max(0.0, now - t0)
        z = min(z, self._takeoff_alt) if p[2] <= self._takeoff_alt else self._takeoff_alt
        self._hold = Setpoint((p[0], p[1], z), self._yaw)
        return self._hold

    def _check_control(self, v, offboard) -> bool:
        if not v.armed:
            self._abort('vehicle disarmed in flight')
            return False
        if not offboard:
            self._abort(f'vehicle left OFFBOARD for {px4.mode_name(v.custom_mode)} '
                        '(pilot or failsafe took over)')
            return False
        return True

    def _on_takeoff(self, now, v, fresh_pos, offboard, commands):
        if not self._check_control(v, offboard):
            return None
        c = self.config
        if self._land_requested:
            return self._begin_landing(now, commands)
        self._climb_setpoint(now)
        if fresh_pos and self._really_up(v):
            if self.path:
                return self._start_following(now, v)
            self._set(State.HOLDING, 'at takeoff altitude; no path, holding', now)
            self._start_hold_reason('no safe path (none received)')
            return self._hold
        if now - self._state_since > c.takeoff_timeout:
            self._log('error', f'takeoff did not reach {self._takeoff_alt:.2f} m above the '
                               f'ground within {c.takeoff_timeout:.0f} s; landing')
            return self._begin_landing(now, commands)
        return self._hold

    def _really_up(self, v) -> bool:
        """At the takeoff height above the ground measured at arming, settled, in the air."""
        c = self.config
        p, q = self._last_position, self._climb[1]
        if abs(p[2] - self._takeoff_alt) > c.takeoff_tolerance:
            return False
        if math.hypot(p[0] - q[0], p[1] - q[1]) > c.takeoff_xy_tolerance:
            return False
        vel = self._last_velocity
        if vel is not None and abs(vel[2]) > c.takeoff_max_vertical_speed:
            return False
        # PX4's land detector: a vehicle still "on the ground" has not taken off.
        return v.landed_state in (px4.LANDED_UNDEFINED, px4.LANDED_IN_AIR)

    def _start_following(self, now, v):
        self._path_new = False
        self._clear_hold()
        self._flight_goal = self.path[-1]
        self.follower = PathFollower(self.path, self.config.follower, self._last_position, now,
                                     yaw=self._yaw, hold_time=self.config.setpoint_period)
        self._set(State.FOLLOWING, f'following a path of {len(self.path)} poses, '
                                   f'{self.follower.length:.1f} m', now)
        self._safety(now)
        return self._follow(now)

    def _follow(self, now, yaw: Optional[float] = None):
        out = self.follower.update(self._last_position, now, self._last_velocity)
        if yaw is not None:
            out = dc_replace(out, yaw=yaw, velocity=(0.0, 0.0, 0.0))
        self._last_out = out
        vel = out.velocity if self.config.follower.velocity_feedforward else None
        sp = Setpoint(self.config.geofence.clamp(out.position), out.yaw, vel)
        self._yaw = out.yaw
        self._hold = Setpoint(sp.position, sp.yaw)
        return sp

    def _on_following(self, now, v, fresh_pos, offboard, commands):
        if not self._check_control(v, offboard):
            return None
        if self._land_requested:
            return self._begin_landing(now, commands)
        if self._path_new and self.path:
            self._replace_path(now)
        if not fresh_pos:
            # No new measurement: keep the last setpoint rather than extrapolate.
            return self._hold
        sp = self._fence_hold(now)
        if sp is not None:
            return sp
        d = self._safety(now)
        if d is not None and d.violation:
            self._safety_stop(d)
            return self._follow(now)
        sp = self._stalled(now, d, commands)
        if sp is not None:
            return sp
        sp = self._follow(now)
        if self._last_out.reached:
            goal = self.follower.goal
            if self.config.land_at_goal:
                self._log('info', 'goal reached')
                return self._begin_landing(now, commands, at=goal)
            self._hold = self._hold_at(goal, self._yaw)
            self._set(State.HOLDING, 'goal reached; holding at the goal', now)
            return self._hold
        return sp

    def _replace_path(self, now):
        self._path_new = False
        self._clear_hold()
        self._flight_goal = self.path[-1]
        n0 = self.follower.length
        self.follower.replace(self.path, self._last_position, now)
        self.follower.set_stop(math.inf)
        self._log('info', f'path replaced ({n0:.1f} m -> {self.follower.length:.1f} m), '
                          'continuing from the current position')
        self._set(State.FOLLOWING, f'following a path of {len(self.path)} poses, '
                                   f'{self.follower.length:.1f} m')

    def _on_holding(self, now, v, fresh_pos, offboard, commands):
        if not self._check_control(v, offboard):
            return None
        if self._land_requested:
            return self._begin_landing(now, commands)
        if self._path_new and self.path and fresh_pos:
            if self.follower is not None:
                # Braking on the old path: hand over without a stop (the carrot keeps
                # its speed; the new path passed the safety check).
                self._replace_path(now)
                return self._on_following(now, v, fresh_pos, offboard, commands)
            return self._start_following(now, v)
        sp = self._hold_too_long(now, commands)
        if sp is not None:
            return sp
        if fresh_pos:
            sp = self._fence_hold(now)
            if sp is not None:
                return sp
        if self.follower is not None and self._hold_stop is not None and fresh_pos:
            # Braking hold: the carrot stops at the hold point; the monitor keeps
            # checking (the stop may only move nearer).
            self._safety(now)
            fol = self.follower
            stopped = (fol.carrot >= fol.stop - 1e-6 or fol.carrot >= fol.length - 1e-6) \
                and self._speed() <= fol.config.settle_speed
            yaw = self._look(now, self._yaw) if stopped and self.hold_reason else None
            return self._follow(now, yaw)
        if self.hold_reason and self._hold is not None and fresh_pos \
                and self._speed() <= self.config.follower.settle_speed:
            # The sweep is centred on the heading the hold began with.
            self._hold = Setpoint(self._hold.position, self._look(now, self._hold.yaw))
            self._yaw = self._hold.yaw
            return self._hold
        return self._hold

    def _begin_landing(self, now, commands, at=None):
        """Land at ``at`` (map ENU [m]; default where the vehicle is): descend under
        offboard control to ``land_handover_height``, then NAV_LAND."""
        self._land_requested = False
        self.follower = None
        c = self.config
        p = self._last_position
        if p is None:
            self._step = 'land'
            self._set(State.LANDING, 'sending NAV_LAND', now)
            self._send(cmd_land(), now, commands)
            return self._hold
        x, y = (at[0], at[1]) if at is not None else (p[0], p[1])
        touchdown = c.land_mode == 'touchdown'
        # Touchdown: aim below the ground so the controller keeps pushing down until PX4's
        # land detector sees the vehicle on it.
        floor = c.ground_z + (-0.3 if touchdown else c.land_handover_height)
        if self._in_control and (touchdown or (c.land_handover_height > 0.0
                                               and p[2] > floor + c.takeoff_tolerance)):
            self._step = 'lower'
            self._lower = (now, (x, y, p[2]), floor)
            self._hold = Setpoint((x, y, p[2]), self._yaw)
            self._set(State.LANDING, 'descending to the ground under offboard control'
                      if touchdown else f'descending to {c.land_handover_height:.2f} m '
                      'before NAV_LAND', now)
            return self._hold
        self._hold = self._hold_at((x, y, p[2]), self._yaw)
        return self._send_land(now, commands)

    def _send_land(self, now, commands):
        self._step = 'land'
        self._set(State.LANDING, 'sending NAV_LAND', now)
        self._send(cmd_land(), now, commands)
        return self._hold

    def _landing_interrupted(self, v, offboard) -> bool:
        """While the landing is still ours (lowering, NAV_LAND not yet confirmed): a disarm
        ends the flight as LANDED, a switch away from OFFBOARD aborts it (the pilot or a
        failsafe took over). True when either happened (the caller then sends nothing)."""
        if not v.armed:
            self._in_control = False
            self._end_flight()
            self._set(State.LANDED, 'vehicle disarmed')
            return True
        if not offboard:
            self._abort(f'vehicle left OFFBOARD for {px4.mode_name(v.custom_mode)} '
                        'while landing')
            return True
        return False

    def _on_lowering(self, now, v, fresh_pos, offboard, commands):
        """The offboard part of a landing: straight down over the landing point."""
        if self._landing_interrupted(v, offboard):
            return None
        c = self.config
        t0, (x, y, z0), floor = self._lower
        z = max(floor, z0 - c.land_descent_speed * max(0.0, now - t0))
        self._hold = Setpoint((x, y, z), self._yaw)
        if c.land_mode == 'touchdown':
            settling = now - t0 - (z0 - floor) / c.land_descent_speed
            if v.landed_state == px4.LANDED_ON_GROUND or settling > c.land_settle_timeout:
                # On the ground (or it never said so): PX4's landing disarms it.
                return self._send_land(now, commands)
            return self._hold
        if fresh_pos and z <= floor + 1e-9:
            p = self._last_position
            down = p[2] <= floor + c.takeoff_tolerance
            slow = self._speed() <= c.follower.settle_speed
            near = math.hypot(p[0] - x, p[1] - y) <= c.land_xy_tolerance
            settling = now - t0 - (z0 - floor) / c.land_descent_speed
            if (down and slow and near) or settling > c.land_settle_timeout:
                return self._send_land(now, commands)
        return self._hold

    def _on_landing(self, now, v, fresh_pos, offboard, commands):
        self._path_new = False      # a path offered while landing does not relaunch
        if self._step == 'lower':
            return self._on_lowering(now, v, fresh_pos, offboard, commands)
        if self._step == 'land':
            if px4.is_auto_land(v.custom_mode) and self._beat_since(v, self._pending.first_sent):
                # PX4 lands by itself now: the stream is no longer ours to send.
                self._in_control = False
                self._pending = None
                self._step = 'descend'
                self._set(State.LANDING, 'AUTO.LAND confirmed; waiting for touchdown')
                return None
            if self._landing_interrupted(v, offboard):
                return None
            res = self._check_pending(v, now, commands)
            limit = self.config.mode_confirm_timeout
            if res == 'accepted' and now - self._pending.accepted_at > limit:
                res = ('NAV_LAND accepted but the vehicle is still in '
                       f'{px4.mode_name(v.custom_mode)} after {limit:.1f} s')
            if res not in ('accepted', 'waiting'):
                # Still in OFFBOARD and ours: keep the hold stream, report the refusal.
                self._pending = None
                self._set(State.ERROR, res + '; holding', level='error')
            return self._hold
        # descending in AUTO.LAND
        if not v.armed and v.landed_state in (px4.LANDED_ON_GROUND, px4.LANDED_UNDEFINED):
            self._end_flight()
            self._set(State.LANDED, 'landed and disarmed')
            return None
        if v.armed and not px4.is_auto_land(v.custom_mode):
            self._abort(f'vehicle left AUTO.LAND for {px4.mode_name(v.custom_mode)} while landing')
        return None

    def _on_landed(self, now, v, fresh_pos, offboard, commands):
        if self._wants_start() and not v.armed and fresh_pos:
            return self._begin(now, v)
        return None

    def _on_aborted(self, now, v, fresh_pos, offboard, commands):
        if self._wants_start() and not v.armed and fresh_pos:
            return self._begin(now, v)
        self._path_new = False
        self._start_requested = False
        return None

    def _on_error(self, now, v, fresh_pos, offboard, commands):
        if self._in_control:
            if not v.armed or not offboard:
                self._in_control = False
                return None
            if self._land_requested:
                return self._begin_landing(now, commands)
            if self._path_new and self.path and fresh_pos:
                return self._start_following(now, v)
            return self._hold
        if self._wants_start() and not v.armed and fresh_pos:
            return self._begin(now, v)
        return None

    def _on_link_lost(self, now, v, fresh_pos, offboard, commands):
        # Unreachable: step() handles LINK_LOST before dispatching (kept for completeness).
        return self._hold if self._in_control else None
