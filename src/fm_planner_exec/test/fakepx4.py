"""A tiny in-process PX4 stand-in for pure state-machine tests (simulated time).

It keeps the rules the controller relies on: 1 Hz heartbeats that show mode changes and
the armed bit only on the next beat, double ACKs for DO_SET_MODE, OFFBOARD and arming
need a live stream, offboard loss -> RTL after 1 s, NAV_LAND -> AUTO.LAND (or RTL) ->
touchdown -> disarm 2 s later. Knobs make it refuse things or drop the link.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from fm_planner_exec import px4
from fm_planner_exec.offboard import Ack, StatusText, VehicleSnapshot

LOITER = px4.custom_mode(px4.MAIN_AUTO, px4.SUB_AUTO_LOITER)
OFFBOARD = px4.custom_mode(px4.MAIN_OFFBOARD)
LAND = px4.custom_mode(px4.MAIN_AUTO, px4.SUB_AUTO_LAND)
RTL = px4.custom_mode(px4.MAIN_AUTO, px4.SUB_AUTO_RTL)
POSCTL = px4.custom_mode(px4.MAIN_POSCTL)


class FakePX4:
    def __init__(self, start=(0.0, 0.0, 0.0), refuse_offboard=False, refuse_arm=False,
                 silent=(), never_arm_bit=False, z_bias=0.0):
        self.t = 0.0
        self.z_bias = z_bias            # the estimate's z error (PX4's ground bias) [m]
        self.pos = np.array(start, dtype=float)
        self.mode = LOITER
        self.shown_mode = LOITER
        self.armed = False
        self.shown_armed = False
        self.arm_time = None
        self.landed_time = None
        self.in_air = False
        self.hb_time = None
        self.next_hb = 0.0
        self.last_sp_time = -1e9
        self.sp = None
        self.acks: dict[int, Ack] = {}
        self.texts: list[StatusText] = []
        self.refuse_offboard = refuse_offboard
        self.refuse_arm = refuse_arm
        self.silent = set(silent)       # commands that get no ACK at all
        self.never_arm_bit = never_arm_bit
        self.link_up = True
        self.commands: list[int] = []
        self.setpoints = 0

    def _ack(self, cmd, result):
        self.acks[cmd] = Ack(cmd, result, self.t)

    def _text(self, text):
        self.texts.append(StatusText(self.t, 4, text))

    def stream_alive(self):
        return self.t - self.last_sp_time < 0.5

    def handle(self, out):
        if not self.link_up:
            return
        if out.setpoint is not None:
            self.sp = out.setpoint
            self.last_sp_time = self.t
            self.setpoints += 1
        for c in out.commands:
            self.commands.append(c.command)
            if c.command in self.silent:
                continue
            if c.command == px4.CMD_DO_SET_MODE:
                if self.refuse_offboard or not self.stream_alive():
                    self._text('Switching to Offboard is currently not available')
                    self._ack(c.command, px4.RESULT_TEMPORARILY_REJECTED)
                else:
                    self.mode = OFFBOARD
                    self._ack(c.command, px4.RESULT_ACCEPTED)
            elif c.command == px4.CMD_COMPONENT_ARM_DISARM:
                if self.refuse_arm or (self.mode == OFFBOARD and not self.stream_alive()):
                    self._text('Arming denied: Resolve system health failures first')
                    self._ack(c.command, px4.RESULT_TEMPORARILY_REJECTED)
                else:
                    self.armed = True
                    self.arm_time = self.t
                    self._ack(c.command, px4.RESULT_ACCEPTED)
            elif c.command == px4.CMD_NAV_LAND:
                self.mode = LAND
                self._ack(c.command, px4.RESULT_ACCEPTED)
            else:
                self._ack(c.command, px4.RESULT_UNSUPPORTED)

    def advance(self, dt):
        self.t += dt
        if self.mode == OFFBOARD and self.armed and not self.stream_alive() \
                and self.t - self.last_sp_time > 1.0:
            self._text('Failsafe activated')
            self.mode = RTL
        if self.armed:
            if self.mode == OFFBOARD and self.sp is not None:
                d = np.array(self.sp.position) - self.pos
                d[2] -= self.z_bias     # the setpoint is in the (biased) estimate's frame
                if self.pos[2] <= 0.0 and d[2] <= 0.0:
                    d[:] = 0.0
                step = d * min(1.0, 2.0 * dt)
                self.pos += step
            elif self.mode == LAND or self.mode == RTL:
                self.pos[2] = max(0.0, self.pos[2] - 0.7 * dt)
            self.in_air = self.pos[2] > 0.05
            if self.mode in (LAND, RTL) and not self.in_air:
                self.landed_time = self.landed_time or self.t
                if self.t - self.landed_time >= 2.0:
                    self.armed = False
        if self.t >= self.next_hb:
            self.next_hb += 1.0
            self.shown_mode = self.mode
            self.shown_armed = self.armed and not self.never_arm_bit
            if self.link_up:
                self.hb_time = self.t

    def snapshot(self) -> VehicleSnapshot:
        landed = px4.LANDED_IN_AIR if self.in_air else px4.LANDED_ON_GROUND
        pos_time = self.t if self.link_up else (self.hb_time or 0.0)
        return VehicleSnapshot(heartbeat_time=self.hb_time, custom_mode=self.shown_mode,
                               armed=self.shown_armed, landed_state=landed,
                               position=(self.pos[0], self.pos[1], self.pos[2] + self.z_bias),
                               position_time=pos_time, yaw=0.0,
                               acks=dict(self.acks), statustexts=tuple(self.texts[-8:]))


def run(ctrl, fake, until, rate=20.0, stop=None, hooks=None):
    """Drive ``ctrl`` against ``fake`` until time ``until`` or ``stop(out)``; returns outs.

    Like the node's LocalFrame, z read is corrected by ``ctrl.ground_offset`` and z sent
    gets it back (the ground measured at arming)."""
    dt = 1.0 / rate
    outs = []
    hooks = dict(hooks or {})
    while fake.t < until:
        for t_hook in sorted(list(hooks)):
            if fake.t >= t_hook:
                hooks.pop(t_hook)(fake, ctrl)
        snap = fake.snapshot()
        g = ctrl.ground_offset
        p = snap.position
        out = ctrl.step(fake.t, replace(snap, position=(p[0], p[1], p[2] - g)))
        outs.append((fake.t, out))
        sp = out.setpoint
        if sp is not None:
            g = ctrl.ground_offset
            sp = replace(sp, position=(sp.position[0], sp.position[1], sp.position[2] + g))
        fake.handle(replace(out, setpoint=sp))
        if stop is not None and stop(out):
            break
        sub = 5
        for _ in range(sub):
            fake.advance(dt / sub)
    return outs
