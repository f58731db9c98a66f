"""PX4's commander/navigator rules as a pure state machine (no sockets, no clock of its own).

What it reproduces (see /work/shared/ARCHITECTURE.md, "PX4 offboard facts" and "PX4 SITL
behaviour observed"): PX4 custom-mode encoding; boot in AUTO.LOITER; the rules for
DO_SET_MODE, ARM/DISARM, NAV_TAKEOFF, NAV_LAND with PX4's COMMAND_ACK results and
STATUSTEXT wording; the offboard setpoint stream (COM_OF_LOSS_T) and its failsafe; the
arming delay, motor spool-up, land detector and both auto-disarms; "return to the last
user-selected mode" after a disarm. Positions are in the *estimator's* local NED frame
(the caller adds any estimator bias); every method takes ``now``, the sim time [s].

The model turns the active mode into a :class:`~fm_planner_sim.dynamics.ControlCommand`
for the position controller (:meth:`Px4Model.control`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from enum import IntEnum
from typing import Optional, Sequence

from fm_planner_core.frames import wrap_pi

from .dynamics import ControlCommand, VehicleState


class MainMode(IntEnum):
    """PX4_CUSTOM_MAIN_MODE_*."""

    MANUAL = 1
    ALTCTL = 2
    POSCTL = 3
    AUTO = 4
    ACRO = 5
    OFFBOARD = 6
    STABILIZED = 7
    RATTITUDE = 8


class AutoSubMode(IntEnum):
    """PX4_CUSTOM_SUB_MODE_AUTO_*."""

    READY = 1
    TAKEOFF = 2
    LOITER = 3
    MISSION = 4
    RTL = 5
    LAND = 6


class LandedState(IntEnum):
    """MAV_LANDED_STATE."""

    UNDEFINED = 0
    ON_GROUND = 1
    IN_AIR = 2
    TAKEOFF = 3
    LANDING = 4


class Result(IntEnum):
    """MAV_RESULT."""

    ACCEPTED = 0
    TEMPORARILY_REJECTED = 1
    DENIED = 2
    UNSUPPORTED = 3
    FAILED = 4


class Severity(IntEnum):
    """MAV_SEVERITY."""

    EMERGENCY = 0
    ALERT = 1
    CRITICAL = 2
    ERROR = 3
    WARNING = 4
    NOTICE = 5
    INFO = 6


# MAV_CMD ids handled here.
CMD_NAV_RETURN_TO_LAUNCH = 20
CMD_NAV_LAND = 21
CMD_NAV_TAKEOFF = 22
CMD_DO_SET_MODE = 176
CMD_COMPONENT_ARM_DISARM = 400
FORCE_MAGIC = 21196

MAV_MODE_FLAG_CUSTOM_MODE_ENABLED = 1
MAV_MODE_FLAG_AUTO_ENABLED = 4
MAV_MODE_FLAG_GUIDED_ENABLED = 8
MAV_MODE_FLAG_STABILIZE_ENABLED = 16
MAV_MODE_FLAG_MANUAL_INPUT_ENABLED = 64
MAV_MODE_FLAG_SAFETY_ARMED = 128
_AUTO_FLAGS = MAV_MODE_FLAG_AUTO_ENABLED | MAV_MODE_FLAG_GUIDED_ENABLED | \
    MAV_MODE_FLAG_STABILIZE_ENABLED
#: The legacy base_mode flags PX4's mavlink module adds per main mode (multicopter).
_MODE_FLAGS = {
    1: MAV_MODE_FLAG_MANUAL_INPUT_ENABLED | MAV_MODE_FLAG_STABILIZE_ENABLED,   # MANUAL
    2: MAV_MODE_FLAG_MANUAL_INPUT_ENABLED | MAV_MODE_FLAG_STABILIZE_ENABLED,   # ALTCTL
    3: (MAV_MODE_FLAG_MANUAL_INPUT_ENABLED | MAV_MODE_FLAG_STABILIZE_ENABLED
        | MAV_MODE_FLAG_GUIDED_ENABLED),                                      # POSCTL
    4: _AUTO_FLAGS,                                                           # AUTO.*
    5: MAV_MODE_FLAG_MANUAL_INPUT_ENABLED,                                    # ACRO
    6: _AUTO_FLAGS,                                                           # OFFBOARD
    7: MAV_MODE_FLAG_MANUAL_INPUT_ENABLED | MAV_MODE_FLAG_STABILIZE_ENABLED,   # STABILIZED
}
MAV_FRAME_LOCAL_NED = 1
MAV_FRAME_BODY_NED = 8

# POSITION_TARGET_TYPEMASK bits.
TM_X, TM_Y, TM_Z = 1, 2, 4
TM_VX, TM_VY, TM_VZ = 8, 16, 32
TM_AX, TM_AY, TM_AZ = 64, 128, 256
TM_FORCE = 512
TM_YAW, TM_YAW_RATE = 1024, 2048

MAV_STATE_STANDBY = 3
MAV_STATE_ACTIVE = 4
MAV_STATE_CRITICAL = 5

ARMING_DENIED_HEALTH = 'Arming denied: Resolve system health failures first'


@dataclass(frozen=True)
class FlightMode:
    """A PX4 flight mode: main mode plus AUTO sub-mode (0 for non-AUTO modes)."""

    main: int
    sub: int = 0

    def __eq__(self, other):
        # The generated __eq__ builds two tuples; the commander compares modes several
        # times per physics step (250 Hz).
        if other is self:
            return True
        if other.__class__ is self.__class__:
            return self.main == other.main and self.sub == other.sub
        return NotImplemented

    @property
    def custom_mode(self) -> int:
        """HEARTBEAT.custom_mode: ``(main << 16) | (sub << 24)``."""
        return (self.main << 16) | (self.sub << 24)

    @classmethod
    def from_custom_mode(cls, custom_mode: int) -> 'FlightMode':
        return cls((custom_mode >> 16) & 0xFF, (custom_mode >> 24) & 0xFF)

    @property
    def name(self) -> str:
        try:
            main = MainMode(self.main)
        except ValueError:
            return f'UNKNOWN({self.main},{self.sub})'
        if main != MainMode.AUTO:
            return main.name
        try:
            return f'AUTO.{AutoSubMode(self.sub).name}'
        except ValueError:
            return f'AUTO.UNKNOWN({self.sub})'

    def __str__(self) -> str:
        return self.name


OFFBOARD = FlightMode(MainMode.OFFBOARD)
LOITER = FlightMode(MainMode.AUTO, AutoSubMode.LOITER)
LAND = FlightMode(MainMode.AUTO, AutoSubMode.LAND)
TAKEOFF = FlightMode(MainMode.AUTO, AutoSubMode.TAKEOFF)
RTL = FlightMode(MainMode.AUTO, AutoSubMode.RTL)
MISSION = FlightMode(MainMode.AUTO, AutoSubMode.MISSION)
POSCTL = FlightMode(MainMode.POSCTL)
_AUTO = int(MainMode.AUTO)   # (an enum member's lookup costs ~0.1 us, at 250 Hz)
#: Auto modes that only make sense in the air; after a disarm PX4 does not return to them.
_IN_AIR_AUTO = (LAND, TAKEOFF, RTL)
#: Modes in which PX4 prevents arming.
_PREVENT_ARMING = (LAND, RTL, MISSION)
#: Human-readable names PX4 uses in its messages.
_PX4_NAMES = {MainMode.MANUAL: 'Manual', MainMode.ALTCTL: 'Altitude', MainMode.POSCTL: 'Position',
              MainMode.ACRO: 'Acro', MainMode.OFFBOARD: 'Offboard',
              MainMode.STABILIZED: 'Stabilized', MainMode.RATTITUDE: 'Rattitude'}
_FAILSAFE_MODES = {'land': LAND, 'rtl': RTL, 'hold': LOITER}
_ACTION_NAMES = {'land': 'Land', 'rtl': 'Return', 'hold': 'Hold'}


@dataclass
class Px4Params:
    """Commander/navigator parameters; names in comments are PX4's."""

    com_of_loss_t: float = 1.0          #: COM_OF_LOSS_T: setpoint stream timeout [s]
    #: offboard-loss action: land | rtl | hold (PX4 SITL without RC: RTL, no hold first)
    failsafe_action: str = 'rtl'
    failsafe_delay: float = 0.2         #: extra delay before the action (SITL shows ~1.2 s) [s]
    #: back to OFFBOARD when the stream returns (PX4 main does, by itself)
    failsafe_resume_offboard: bool = True
    failsafe_resume_delay: float = 0.25  #: stream must be back this long first [s]
    arm_delay: float = 0.5              #: ACK -> armed (the heartbeat's phase adds 0..1 s) [s]
    spoolup_time: float = 1.0           #: COM_SPOOLUP_TIME: no thrust after arming [s]
    disarm_preflight: float = 10.0      #: COM_DISARM_PRFLT: armed without takeoff [s]
    disarm_land: float = 2.0            #: COM_DISARM_LAND: after landing is detected [s]
    takeoff_detect_time: float = 0.3    #: airborne this long -> "Takeoff detected" [s]
    land_detect_time: float = 1.5       #: on the ground, still, this long -> landed [s]
    land_speed: float = 0.7             #: MPC_LAND_SPEED [m/s]
    takeoff_alt: float = 1.5            #: MIS_TAKEOFF_ALT, above the current height [m]
    rtl_return_alt: float = 1.5         #: RTL_RETURN_ALT above home [m]
    estimator_init_time: float = 1.5    #: boot -> position estimate valid [s]
    position_source: str = 'internal'   #: internal (valid after init) | vision (needs VPE)
    vision_timeout: float = 0.5         #: vision data older than this is lost [s]
    rc_available: bool = False          #: manual modes need RC; PX4 refuses them without
    double_set_mode_ack: bool = True    #: accepted DO_SET_MODE is acked twice (as SITL)
    #: OFFBOARD needs a live setpoint stream (PX4 <= 1.14); PX4 main accepts the switch
    #: without one and refuses ARM instead ("Arming denied: Resolve system health ...")
    offboard_needs_signal: bool = False
    deny_offboard: bool = False         #: fault injection: OFFBOARD always refused
    deny_arming: bool = False           #: fault injection: arming always refused

    def __post_init__(self):
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, float) and not (math.isfinite(v) and v >= 0.0):
                raise ValueError(f'px4 parameter {f.name} must be finite and >= 0, got {v!r}')
        if self.failsafe_action not in _FAILSAFE_MODES:
            raise ValueError(f'failsafe_action must be one of {sorted(_FAILSAFE_MODES)}, '
                             f'got {self.failsafe_action!r}')
        if self.position_source not in ('internal', 'vision'):
            raise ValueError(f"position_source must be 'internal' or 'vision', "
                             f'got {self.position_source!r}')
        if self.com_of_loss_t <= 0.0:
            raise ValueError('com_of_loss_t must be > 0')

    @classmethod
    def from_dict(cls, d: dict | None) -> 'Px4Params':
        d = dict(d or {})
        types = {f.name: f.type for f in fields(cls)}
        unknown = set(d) - set(types)
        if unknown:
            raise ValueError(f'unknown px4 parameters: {", ".join(sorted(unknown))}')
        out = {}
        for k, v in d.items():
            t = types[k]
            out[k] = bool(v) if t in (bool, 'bool') else str(v) if t in (str, 'str') else float(v)
        return cls(**out)


@dataclass(frozen=True)
class CommandReply:
    """How to answer a COMMAND_LONG: ``acks`` identical COMMAND_ACKs with ``result``."""

    result: Result
    acks: int = 1


@dataclass
class Setpoint:
    """An accepted offboard setpoint in local NED (per-axis None = not controlled)."""

    pos: tuple = (None, None, None)
    vel: tuple = (None, None, None)
    acc: tuple = (None, None, None)
    yaw: Optional[float] = None
    yaw_rate: Optional[float] = None
    type_mask: int = 0
    time: float = 0.0


class Px4Model:
    """The vehicle's commander, navigator and land detector.

    Call :meth:`update` once per physics step with the current state (estimator frame),
    then :meth:`control` for the position controller's command. Messages PX4 would send
    as STATUSTEXT accumulate in :attr:`statustexts` (drain with :meth:`pop_statustexts`).
    """

    def __init__(self, params: Px4Params | None = None, now: float = 0.0):
        self.p = params or Px4Params()
        self.boot_time = now
        self.now = now
        self.mode: FlightMode = LOITER
        self.user_mode: FlightMode = LOITER
        self.armed = False
        self._arm_at: Optional[float] = None
        self.armed_since: Optional[float] = None
        self.landed = True
        self._airborne_since: Optional[float] = None
        self._still_since: Optional[float] = None
        self.landed_since: Optional[float] = now
        self.took_off = False
        self.setpoint: Optional[Setpoint] = None
        self._offboard_sp: Optional[Setpoint] = None   # what _offboard_cmd was made of
        self._offboard_cmd = ControlCommand(motors=False)
        self.setpoints_accepted = 0
        self.setpoints_ignored = 0
        self.failsafe = False
        self.failsafe_reason = ''
        self._back_since: Optional[float] = None
        self._vision_times: list[float] = []
        self.vision_count = 0
        self.state = VehicleState()
        self.home: tuple[float, float, float] = (0.0, 0.0, 0.0)
        self._hold: tuple[float, float, float] = (0.0, 0.0, 0.0)
        self._hold_yaw = 0.0
        self._mode_since = now
        self._takeoff_z = 0.0
        self._rtl_phase = 'climb'
        self.statustexts: list[tuple[int, str]] = []
        self.events: list[str] = []   # human-readable log of transitions

    # -- small helpers -------------------------------------------------------------
    def _text(self, severity: Severity, text: str) -> None:
        self.statustexts.append((int(severity), text))
        self.events.append(f'{severity.name}: {text}')

    def pop_statustexts(self) -> list[tuple[int, str]]:
        out, self.statustexts = self.statustexts, []
        return out

    def pop_events(self) -> list[str]:
        out, self.events = self.events, []
        return out

    @property
    def position_valid(self) -> bool:
        """Whether the estimator has a local position (LOCAL_POSITION_NED is sent then)."""
        if self.now - self.boot_time < self.p.estimator_init_time:
            return False
        if self.p.position_source == 'vision':
            return bool(self._vision_times) and (
                self.now - self._vision_times[-1] <= self.p.vision_timeout)
        return True

    @property
    def offboard_signal(self) -> bool:
        """A setpoint was accepted within COM_OF_LOSS_T."""
        return (self.setpoint is not None
                and self.now - self.setpoint.time <= self.p.com_of_loss_t)

    @property
    def motors_running(self) -> bool:
        return self.armed and self.armed_since is not None and (
            self.now - self.armed_since >= self.p.spoolup_time)

    @property
    def custom_mode(self) -> int:
        return self.mode.custom_mode

    @property
    def base_mode(self) -> int:
        """HEARTBEAT.base_mode as PX4 fills it: custom-mode bit, armed bit, mode flags.

        PX4 also sets the legacy AUTO/GUIDED/STABILIZE/MANUAL_INPUT flags per mode, so
        clients must test bits (``& 128``), never compare the whole value.
        """
        flags = _MODE_FLAGS.get(self.mode.main, 0)
        return (MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | flags
                | (MAV_MODE_FLAG_SAFETY_ARMED if self.armed else 0))

    @property
    def system_status(self) -> int:
        if self.failsafe:
            return MAV_STATE_CRITICAL
        return MAV_STATE_ACTIVE if self.armed else MAV_STATE_STANDBY

    @property
    def landed_state(self) -> LandedState:
        if self.landed:
            return LandedState.ON_GROUND
        if self.mode == TAKEOFF:
            return LandedState.TAKEOFF
        if self.mode == LAND or (self.mode == RTL and self._rtl_phase == 'land'):
            return LandedState.LANDING
        return LandedState.IN_AIR

    def vision_rate(self, window: float = 2.0) -> float:
        """Rate of VISION_POSITION_ESTIMATE over the last ``window`` seconds [Hz]."""
        recent = [t for t in self._vision_times if self.now - t <= window]
        return len(recent) / window if recent else 0.0

    # -- mode changes ----------------------------------------------------------------
    def _enter(self, mode: FlightMode, user: bool) -> None:
        """Switch to ``mode``; ``user`` = chosen by a command (not a failsafe/automatic)."""
        if user and mode not in _IN_AIR_AUTO:
            self.user_mode = mode
        if mode == self.mode:
            return
        prev = self.mode
        self.mode = mode
        self._mode_since = self.now
        s = self.state
        self._hold = s.pos
        self._hold_yaw = s.yaw
        if mode == TAKEOFF and self._takeoff_z >= 0.0:
            # No explicit altitude: MIS_TAKEOFF_ALT above where the vehicle is.
            self._takeoff_z = s.pos[2] - self.p.takeoff_alt
        elif mode == RTL:
            self._rtl_phase = 'climb'
        self.events.append(f'mode {prev} -> {mode}')

    def _disarm(self, reason: str) -> None:
        self.armed = False
        self._arm_at = None
        self.armed_since = None
        self._text(Severity.INFO, f'Disarmed by {reason}')
        if self.failsafe:
            self.failsafe = False
            self.failsafe_reason = ''
        # PX4 goes back to the last mode the user selected.
        self._enter(self.user_mode, user=False)

    # -- inputs ----------------------------------------------------------------------
    def handle_command(self, command: int, params: Sequence[float], now: float) -> CommandReply:
        """Apply a COMMAND_LONG (``params`` = param1..param7) and say how to ACK it."""
        self.now = now
        p = [float(v) for v in (list(params) + [math.nan] * 7)[:7]]
        if command == CMD_DO_SET_MODE:
            return self._cmd_set_mode(p)
        if command == CMD_COMPONENT_ARM_DISARM:
            return self._cmd_arm(p)
        if command == CMD_NAV_TAKEOFF:
            return self._cmd_takeoff(p)
        if command == CMD_NAV_LAND:
            return self._cmd_mode_command(LAND)
        if command == CMD_NAV_RETURN_TO_LAUNCH:
            return self._cmd_mode_command(RTL)
        return CommandReply(Result.UNSUPPORTED)

    def set_mode(self, base_mode: int, custom_mode: int, now: float) -> Result:
        """The legacy SET_MODE message (no ACK in MAVLink; result for logs/tests)."""
        m = FlightMode.from_custom_mode(int(custom_mode))
        return self._cmd_set_mode([float(base_mode), float(m.main), float(m.sub)]).result

    def _cmd_set_mode(self, p: list[float]) -> CommandReply:
        if not all(math.isfinite(v) for v in p[:3]):
            return CommandReply(Result.DENIED)
        base, main, sub = int(p[0]), int(p[1]), int(p[2])
        if not base & MAV_MODE_FLAG_CUSTOM_MODE_ENABLED:
            return CommandReply(Result.TEMPORARILY_REJECTED)
        if main == MainMode.AUTO:
            target = FlightMode(main, sub)
        else:
            target = FlightMode(main, 0)
        ok = self._mode_allowed(target)
        if not ok:
            return CommandReply(Result.TEMPORARILY_REJECTED)
        if self.failsafe and target != self.mode:
            # A mode change by the user takes over from the failsafe.
            self.failsafe = False
            self.failsafe_reason = ''
        if target == TAKEOFF:
            self._takeoff_z = 0.0
        self._enter(target, user=True)
        return CommandReply(Result.ACCEPTED, 2 if self.p.double_set_mode_ack else 1)

    def _mode_allowed(self, target: FlightMode) -> bool:
        """PX4's mode requirements; posts PX4's refusal text when not."""
        try:
            main = MainMode(target.main)
        except ValueError:
            return False
        if main == MainMode.OFFBOARD:
            if (self.p.offboard_needs_signal and not self.offboard_signal) \
                    or self.p.deny_offboard:
                self._text(Severity.CRITICAL, 'Switching to Offboard is currently not possible')
                self._text(Severity.INFO, 'No offboard signal')
                return False
            return True
        if main == MainMode.AUTO:
            if target.sub not in (AutoSubMode.LOITER, AutoSubMode.LAND, AutoSubMode.TAKEOFF,
                                  AutoSubMode.RTL, AutoSubMode.MISSION):
                return False
            if target.sub == AutoSubMode.MISSION:
                self._text(Severity.CRITICAL, 'Switching to Mission is currently not possible')
                self._text(Severity.INFO, 'No valid mission available')
                return False
            if not self.position_valid:
                self._text(Severity.CRITICAL, f'Switching to {target} is currently not possible')
                self._text(Severity.INFO, 'No valid local position estimate')
                return False
            return True
        # Manual modes need a pilot's sticks.
        if not self.p.rc_available:
            self._text(Severity.CRITICAL,
                       f'Switching to {_PX4_NAMES.get(main, main.name)} is currently not possible')
            self._text(Severity.INFO, 'No manual control input')
            return False
        return True

    def _cmd_arm(self, p: list[float]) -> CommandReply:
        if p[0] == 1.0:
            if self.armed or self._arm_at is not None:
                return CommandReply(Result.ACCEPTED)
            if not self.position_valid or self.p.deny_arming:
                self._text(Severity.CRITICAL, ARMING_DENIED_HEALTH)
                return CommandReply(Result.TEMPORARILY_REJECTED)
            if self.mode == OFFBOARD and not self.offboard_signal:
                self._text(Severity.CRITICAL, ARMING_DENIED_HEALTH)
                return CommandReply(Result.TEMPORARILY_REJECTED)
            if self.mode in _PREVENT_ARMING:
                self._text(Severity.CRITICAL,
                           f'Arming denied: {self.mode} mode is not suitable for arming')
                return CommandReply(Result.TEMPORARILY_REJECTED)
            self._arm_at = self.now + self.p.arm_delay
            return CommandReply(Result.ACCEPTED)
        if p[0] == 0.0:
            if not self.armed:
                self._arm_at = None
                return CommandReply(Result.ACCEPTED)
            if not self.landed and p[1] != FORCE_MAGIC:
                self._text(Severity.CRITICAL, 'Disarming denied: not landed')
                return CommandReply(Result.TEMPORARILY_REJECTED)
            self._disarm('external command')
            return CommandReply(Result.ACCEPTED)
        return CommandReply(Result.DENIED)

    def _cmd_takeoff(self, p: list[float]) -> CommandReply:
        if not self.position_valid:
            self._text(Severity.CRITICAL, 'Takeoff denied: no valid local position estimate')
            return CommandReply(Result.TEMPORARILY_REJECTED)
        # param7 is an AMSL altitude; the sim's home is at 0 m AMSL.
        alt = p[6]
        self._takeoff_z = -alt if math.isfinite(alt) and alt > 0.0 else 0.0
        if self.failsafe:
            self.failsafe = False
        self._enter(TAKEOFF, user=True)
        return CommandReply(Result.ACCEPTED)

    def _cmd_mode_command(self, mode: FlightMode) -> CommandReply:
        if not self.position_valid:
            self._text(Severity.CRITICAL, f'Switching to {mode} is currently not possible')
            return CommandReply(Result.TEMPORARILY_REJECTED)
        if self.failsafe:
            self.failsafe = False
        self._enter(mode, user=True)
        return CommandReply(Result.ACCEPTED)

    def handle_setpoint(self, frame: int, type_mask: int, pos: Sequence[float],
                        vel: Sequence[float], acc: Sequence[float], yaw: float,
                        yaw_rate: float, now: float) -> bool:
        """A SET_POSITION_TARGET_LOCAL_NED addressed to us; True when accepted.

        Accepted setpoints (and only those) keep the offboard stream alive. Rejected:
        frames other than LOCAL_NED/BODY_NED, the force bit, an axis with nothing to
        control, and non-finite values in used fields.
        """
        self.now = now
        if frame not in (MAV_FRAME_LOCAL_NED, MAV_FRAME_BODY_NED) or type_mask & TM_FORCE:
            self.setpoints_ignored += 1
            return False
        bits_p, bits_v, bits_a = (TM_X, TM_Y, TM_Z), (TM_VX, TM_VY, TM_VZ), (TM_AX, TM_AY, TM_AZ)
        out = [[None] * 3, [None] * 3, [None] * 3]
        for i in range(3):
            any_used = False
            for k, (bits, vals) in enumerate(((bits_p, pos), (bits_v, vel), (bits_a, acc))):
                if not type_mask & bits[i]:
                    v = float(vals[i])
                    if not math.isfinite(v):
                        self.setpoints_ignored += 1
                        return False
                    out[k][i] = v
                    any_used = True
            if not any_used:
                self.setpoints_ignored += 1
                return False
        sp_yaw = sp_rate = None
        if not type_mask & TM_YAW:
            if not math.isfinite(yaw):
                self.setpoints_ignored += 1
                return False
            sp_yaw = float(yaw)
        if not type_mask & TM_YAW_RATE:
            if not math.isfinite(yaw_rate):
                self.setpoints_ignored += 1
                return False
            sp_rate = float(yaw_rate)
        if frame == MAV_FRAME_BODY_NED:
            # Body frame: offsets/velocities about the current heading and position.
            s = self.state
            c, sn = math.cos(s.yaw), math.sin(s.yaw)

            def rot(v, origin):
                if v[0] is None or v[1] is None:
                    if v[0] is None and v[1] is None:
                        xy = (None, None)
                    else:
                        self.setpoints_ignored += 1
                        raise _Reject()
                else:
                    xy = (origin[0] + c * v[0] - sn * v[1], origin[1] + sn * v[0] + c * v[1])
                z = None if v[2] is None else origin[2] + v[2]
                return (xy[0], xy[1], z)
            try:
                out[0] = list(rot(out[0], s.pos))
                out[1] = list(rot(out[1], (0.0, 0.0, 0.0)))
                out[2] = list(rot(out[2], (0.0, 0.0, 0.0)))
            except _Reject:
                return False
            if sp_yaw is not None:
                sp_yaw = wrap_pi(s.yaw + sp_yaw)
        self.setpoint = Setpoint(tuple(out[0]), tuple(out[1]), tuple(out[2]), sp_yaw, sp_rate,
                                 int(type_mask), now)
        self.setpoints_accepted += 1
        return True

    def handle_vision(self, now: float) -> None:
        """A VISION_POSITION_ESTIMATE arrived (it counts as a position source)."""
        self.now = now
        self.vision_count += 1
        self._vision_times.append(now)
        cutoff = now - 5.0
        if self._vision_times[0] < cutoff:
            self._vision_times = [t for t in self._vision_times if t >= cutoff]

    # -- time ------------------------------------------------------------------------
    def update(self, now: float, state: VehicleState) -> None:
        """Advance timers: arming, land detector, auto-disarm, failsafes, navigator."""
        self.now = now
        self.state = state
        if self._arm_at is not None and now >= self._arm_at:
            self._arm_at = None
            self.armed = True
            self.armed_since = now
            self.took_off = False
            self.home = state.pos
            self._text(Severity.INFO, 'Armed by external command')
        self._land_detector(now, state)
        if self.armed:
            # Each of these does nothing while disarmed (not calling them spares the CPU).
            self._auto_disarm(now)
            self._offboard_failsafe(now)
            self._position_failsafe(now)
        elif self.failsafe:
            self._offboard_failsafe(now)  # its resume part does not need the arming
        if self.mode.main == _AUTO:
            self._navigator(now, state)   # only AUTO sub-modes navigate

    def _land_detector(self, now: float, s: VehicleState) -> None:
        p = self.p
        if self.landed:
            self._still_since = None
            if self.motors_running and not s.on_ground:
                if self._airborne_since is None:
                    self._airborne_since = now
                if now - self._airborne_since >= p.takeoff_detect_time:
                    self.landed = False
                    self.landed_since = None
                    self.took_off = self.armed
                    self._text(Severity.INFO, 'Takeoff detected')
            else:
                self._airborne_since = None
        else:
            self._airborne_since = None
            if s.on_ground:
                vx, vy, vz = s.vel
                still = math.sqrt(vx * vx + vy * vy + vz * vz) < 0.1
            else:
                still = False
            if still:
                if self._still_since is None:
                    self._still_since = now
                if now - self._still_since >= p.land_detect_time:
                    self.landed = True
                    self.landed_since = now
                    self._text(Severity.INFO, 'Landing detected')
            else:
                self._still_since = None

    def _auto_disarm(self, now: float) -> None:
        if not self.armed or not self.landed:
            return
        p = self.p
        if self.took_off or self.mode == LAND or (self.mode == RTL and self._rtl_phase == 'land'):
            since = max(self.landed_since or now, self.armed_since or now)
            if self.mode == LAND and not self.took_off:
                since = max(since, self._mode_since)
            if now - since >= p.disarm_land:
                self._disarm('landing')
        elif self.armed_since is not None and now - self.armed_since >= p.disarm_preflight:
            self._disarm('auto preflight disarming')

    def _offboard_failsafe(self, now: float) -> None:
        p = self.p
        if self.failsafe and self.failsafe_reason == 'offboard':
            if p.failsafe_resume_offboard and self.offboard_signal:
                if self._back_since is None:
                    self._back_since = now
                if now - self._back_since >= p.failsafe_resume_delay:
                    self.failsafe = False
                    self.failsafe_reason = ''
                    self._back_since = None
                    self._enter(OFFBOARD, user=False)
                    self._text(Severity.INFO, 'Failsafe cleared, resuming Offboard')
            else:
                self._back_since = None
            return
        if self.mode != OFFBOARD or not self.armed or self.offboard_signal:
            return
        lost_at = (self.setpoint.time + p.com_of_loss_t) if self.setpoint else now
        if now - lost_at >= p.failsafe_delay:
            action = _FAILSAFE_MODES[p.failsafe_action]
            self.failsafe = True
            self.failsafe_reason = 'offboard'
            self._back_since = None
            self._text(Severity.CRITICAL, 'Failsafe activated')
            self._text(Severity.INFO, f'No offboard signal, switching to '
                                      f'{_ACTION_NAMES[p.failsafe_action]}')
            self._enter(action, user=False)

    def _position_failsafe(self, now: float) -> None:
        if (self.armed and not self.landed and not self.position_valid
                and not (self.failsafe and self.failsafe_reason == 'position')):
            self.failsafe = True
            self.failsafe_reason = 'position'
            self._text(Severity.CRITICAL, 'Failsafe activated')
            self._text(Severity.INFO, 'No local position estimate, switching to Land')
            self._enter(LAND, user=False)

    def _navigator(self, now: float, s: VehicleState) -> None:
        if self.mode == TAKEOFF and not self.landed and s.pos[2] <= self._takeoff_z + 0.1:
            self._enter(LOITER, user=False)
        elif self.mode == RTL:
            if self._rtl_phase == 'climb' and s.pos[2] <= self._rtl_alt() + 0.1:
                self._rtl_phase = 'return'
            if self._rtl_phase == 'return' and math.hypot(s.pos[0] - self.home[0],
                                                          s.pos[1] - self.home[1]) < 0.3:
                self._rtl_phase = 'land'

    def _rtl_alt(self) -> float:
        return min(self._hold[2], self.home[2] - self.p.rtl_return_alt)

    # -- output ----------------------------------------------------------------------
    def control(self) -> ControlCommand:
        """Command for the position controller in the estimator's NED frame."""
        if not self.motors_running:
            return ControlCommand(motors=False)
        m, s = self.mode, self.state
        hold = self._hold
        if m == OFFBOARD and self.setpoint is not None:
            sp = self.setpoint
            if sp is not self._offboard_sp:
                # One command per accepted setpoint (they come at 10-50 Hz, this runs at
                # the physics rate); callers share it and must not change it (none does).
                self._offboard_sp = sp
                self._offboard_cmd = ControlCommand(True, sp.pos, sp.vel, sp.acc, sp.yaw,
                                                    sp.yaw_rate)
            return self._offboard_cmd
        if m == TAKEOFF:
            return ControlCommand(True, (hold[0], hold[1], self._takeoff_z), yaw=self._hold_yaw)
        if m == LAND or (m == RTL and self._rtl_phase == 'land'):
            xy = hold if m == LAND else self.home
            return ControlCommand(True, (xy[0], xy[1], None), (None, None, self.p.land_speed),
                                  yaw=self._hold_yaw, z_vel_max_dn=self.p.land_speed)
        if m == RTL:
            z = self._rtl_alt()
            if self._rtl_phase == 'climb':
                return ControlCommand(True, (hold[0], hold[1], z), yaw=self._hold_yaw)
            return ControlCommand(True, (self.home[0], self.home[1], z), yaw=self._hold_yaw)
        if self.landed:
            # Hold (or anything else) on the ground: stay down at idle.
            return ControlCommand(True, (s.pos[0], s.pos[1], None), (None, None, 0.5),
                                  yaw=s.yaw)
        return ControlCommand(True, hold, yaw=self._hold_yaw)


class _Reject(Exception):
    """Internal: a body-frame setpoint with only one horizontal component."""
