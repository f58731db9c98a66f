"""PX4 protocol constants the executor relies on (custom modes, commands, ACK results).

Values are from PX4's ``px4_custom_mode.h`` and the MAVLink common dialect; they are
spelled out here (not looked up in pymavlink) so the pure modules need no MAVLink import.
"""

from __future__ import annotations

# Main modes (custom_mode bits 16..23).
MAIN_MANUAL = 1
MAIN_ALTCTL = 2
MAIN_POSCTL = 3
MAIN_AUTO = 4
MAIN_ACRO = 5
MAIN_OFFBOARD = 6
MAIN_STABILIZED = 7
MAIN_RATTITUDE = 8

# AUTO sub-modes (custom_mode bits 24..31).
SUB_AUTO_READY = 1
SUB_AUTO_TAKEOFF = 2
SUB_AUTO_LOITER = 3
SUB_AUTO_MISSION = 4
SUB_AUTO_RTL = 5
SUB_AUTO_LAND = 6
SUB_AUTO_FOLLOW = 8
SUB_AUTO_PRECLAND = 9

_MAIN_NAMES = {MAIN_MANUAL: 'MANUAL', MAIN_ALTCTL: 'ALTCTL', MAIN_POSCTL: 'POSCTL',
               MAIN_AUTO: 'AUTO', MAIN_ACRO: 'ACRO', MAIN_OFFBOARD: 'OFFBOARD',
               MAIN_STABILIZED: 'STABILIZED', MAIN_RATTITUDE: 'RATTITUDE'}
_AUTO_NAMES = {SUB_AUTO_READY: 'READY', SUB_AUTO_TAKEOFF: 'TAKEOFF', SUB_AUTO_LOITER: 'LOITER',
               SUB_AUTO_MISSION: 'MISSION', SUB_AUTO_RTL: 'RTL', SUB_AUTO_LAND: 'LAND',
               SUB_AUTO_FOLLOW: 'FOLLOW_TARGET', SUB_AUTO_PRECLAND: 'PRECLAND'}

#: PX4 sends HEARTBEAT at 1 Hz [s].
HEARTBEAT_PERIOD = 1.0

# HEARTBEAT base_mode bits.
MODE_FLAG_CUSTOM_MODE_ENABLED = 1
MODE_FLAG_SAFETY_ARMED = 128

# Commands (COMMAND_LONG).
CMD_NAV_LAND = 21
CMD_NAV_TAKEOFF = 22
CMD_DO_SET_MODE = 176
CMD_COMPONENT_ARM_DISARM = 400

# COMMAND_ACK results.
RESULT_ACCEPTED = 0
RESULT_TEMPORARILY_REJECTED = 1
RESULT_DENIED = 2
RESULT_UNSUPPORTED = 3
RESULT_FAILED = 4
RESULT_IN_PROGRESS = 5
RESULT_CANCELLED = 6
RESULT_NAMES = {0: 'ACCEPTED', 1: 'TEMPORARILY_REJECTED', 2: 'DENIED', 3: 'UNSUPPORTED',
                4: 'FAILED', 5: 'IN_PROGRESS', 6: 'CANCELLED'}

# EXTENDED_SYS_STATE.landed_state.
LANDED_UNDEFINED = 0
LANDED_ON_GROUND = 1
LANDED_IN_AIR = 2
LANDED_TAKEOFF = 3
LANDED_LANDING = 4

# SET_POSITION_TARGET_LOCAL_NED.
FRAME_LOCAL_NED = 1
#: Position + yaw; velocity, acceleration and yaw rate ignored (0x09F8).
TYPE_MASK_POSITION_YAW = 2552
#: Position + velocity feed-forward + yaw; acceleration and yaw rate ignored (0x09C0).
TYPE_MASK_POSITION_VELOCITY_YAW = 2496


def custom_mode(main: int, sub: int = 0) -> int:
    """PX4 ``custom_mode`` word of a main mode and sub mode."""
    return (int(main) << 16) | (int(sub) << 24)


def main_mode(custom: int) -> int:
    return (int(custom) >> 16) & 0xFF


def sub_mode(custom: int) -> int:
    return (int(custom) >> 24) & 0xFF


def mode_name(custom: int | None) -> str:
    """Human name of a PX4 ``custom_mode`` word, e.g. ``"OFFBOARD"``, ``"AUTO.LAND"``."""
    if custom is None:
        return ''
    main, sub = main_mode(custom), sub_mode(custom)
    name = _MAIN_NAMES.get(main, f'MODE{main}')
    if main == MAIN_AUTO:
        return f'AUTO.{_AUTO_NAMES.get(sub, str(sub))}'
    return name


def is_offboard(custom: int | None) -> bool:
    return custom is not None and main_mode(custom) == MAIN_OFFBOARD


def is_auto_land(custom: int | None) -> bool:
    return (custom is not None and main_mode(custom) == MAIN_AUTO
            and sub_mode(custom) in (SUB_AUTO_LAND, SUB_AUTO_PRECLAND))


def result_name(result: int) -> str:
    return RESULT_NAMES.get(int(result), f'RESULT{int(result)}')
