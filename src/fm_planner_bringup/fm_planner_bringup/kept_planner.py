"""One planner process kept across a benchmark worker's missions.

Starting the planner server is most of a short mission's cost when it loads a model: the
shipped LM planner takes about 6 CPU-seconds and 9 s to be ready on the 2-core dev
machine (torch and its weights), against a lockstep flight of a few seconds. A benchmark
worker therefore starts the planner once and, before each mission, sets that mission's
planner parameters (atomically, through the node's parameter service) and calls its
``~/reset`` service (:meth:`fm_planner_core.server.PlannerCore.reset`): the next mission
sees a planner with no goal, no obstacles, no vehicle pose, no replanning memory and no
latched path or reports, as a fresh process would, with its backends still loaded.

Everything else (simulator, executor, camera, detector, recorder) still starts anew for
every mission. The process is restarted whenever what it was started with differs (its
command line, ROS domain, or the set of per-mission parameter names, so no value of an
earlier mission can linger) or it died.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Mapping

from .launcher import ProcessFailure, ProcessSpec, Supervisor

#: The planner node's name (``fm_planner_server`` ``planner``): its services.
NODE = 'planner'
#: How long a parameter set / reset waits for an answer before it asks again [s]: an
#: answer can be lost on first contact (fm_planner_ros.services).
RESEND_AFTER = 3.0


class KeptPlannerError(RuntimeError):
    """The kept planner could not be prepared for a mission (the mission is an ERROR)."""


def _float_lists(value: Any) -> Any:
    # Bounds come as [int, float] from YAML-ish callers: a DOUBLE_ARRAY parameter must
    # get floats only, or the set is refused as the wrong type.
    if isinstance(value, (list, tuple)) and value and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
        return [float(v) for v in value]
    return value


class KeptPlanner:
    """See the module docstring.

    Args:
        log_dir: where the kept process's ``planner.log`` is written (each mission gets
            its own part of it in its run directory).
    """

    def __init__(self, log_dir: str | os.PathLike):
        self.log_dir = Path(log_dir)
        self._sup: Supervisor | None = None
        self._key: tuple | None = None
        self._client = None     # (domain, context, node, executor) for the service calls
        #: Processes started so far, and missions prepared on the current one.
        self.starts = 0
        self.missions = 0

    @staticmethod
    def key(spec: ProcessSpec, param_names) -> tuple:
        return (tuple(str(c) for c in spec.cmd), tuple(sorted(spec.env.items())),
                spec.nice, spec.rt_priority, os.environ.get('ROS_DOMAIN_ID', ''),
                tuple(sorted(param_names)))

    def ensure(self, spec: ProcessSpec, first_params_file: str | os.PathLike,
               param_names) -> bool:
        """Have a planner started with ``spec`` running (True: it was started now).

        ``spec`` is the planner's command without the per-mission parameters; a new
        process also gets ``first_params_file`` (this mission's values), so its start is
        exactly a fresh mission's."""
        key = self.key(spec, param_names)
        if self._sup is not None and key == self._key and self.failure() is None:
            return False
        self.stop()
        self._sup = Supervisor(self.log_dir, echo=None)
        self._sup.start(ProcessSpec(spec.name, list(spec.cmd) + [
            '--params-file', str(first_params_file)], spec.env, spec.required, spec.nice,
            spec.rt_priority))
        self._key, self.missions = key, 0
        self.starts += 1
        return True

    def failure(self) -> ProcessFailure | None:
        """Why the kept process is gone (None while it runs)."""
        return self._sup.poll_failures() if self._sup is not None else None

    def cpu_seconds(self) -> float:
        """CPU time [s] the current process has used so far (0 when none)."""
        if self._sup is None:
            return 0.0
        return float(self._sup.cpu_seconds().get(NODE, 0.0))

    @property
    def log_path(self) -> Path:
        return self.log_dir / f'{NODE}.log'

    def log_size(self) -> int:
        try:
            return self.log_path.stat().st_size
        except OSError:
            return 0

    def log_since(self, offset: int) -> str:
        """What the process logged since byte ``offset`` (a mission's part)."""
        try:
            with open(self.log_path, 'rb') as f:
                f.seek(offset)
                return f.read().decode('utf-8', 'replace')
        except OSError:
            return ''

    def prepare(self, params: Mapping[str, Any], timeout: float) -> str:
        """Set ``params`` on the planner (all at once) and reset it. Returns the reset's
        summary. Call it before the mission's own nodes exist: a reader created before
        the reset could still get the last mission's latched path.

        Raises:
            KeptPlannerError: a service did not come within ``timeout`` [s] (the planner may
                still be loading its model: give it that long), or refused.
        """
        from rcl_interfaces.srv import SetParametersAtomically
        from rclpy.parameter import Parameter
        from std_srvs.srv import Trigger
        node = self._client_node()
        set_cli = node.create_client(SetParametersAtomically,
                                     f'{NODE}/set_parameters_atomically')
        reset_cli = node.create_client(Trigger, f'{NODE}/reset')
        try:
            req = SetParametersAtomically.Request()
            req.parameters = [Parameter(n, value=_float_lists(v)).to_parameter_msg()
                              for n, v in params.items()]
            res = self._call(set_cli, req, timeout, 'set_parameters_atomically')
            if not res.result.successful:
                raise KeptPlannerError(f'the kept planner refused this mission\'s parameters: '
                                       f'{res.result.reason}')
            res = self._call(reset_cli, Trigger.Request(), timeout, 'reset')
            if not res.success:
                raise KeptPlannerError(f'the kept planner did not reset: {res.message}')
        finally:
            node.destroy_client(set_cli)
            node.destroy_client(reset_cli)
        self.missions += 1
        return res.message

    def _client_node(self):
        """This object's own node for the service calls (in the current ROS domain)."""
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        domain = os.environ.get('ROS_DOMAIN_ID', '')
        if self._client is not None and self._client[0] != domain:
            self._close_client()
        if self._client is None:
            ctx = rclpy.context.Context()
            rclpy.init(context=ctx)
            node = rclpy.create_node('kept_planner_client', context=ctx)
            ex = SingleThreadedExecutor(context=ctx)
            ex.add_node(node)
            self._client = (domain, ctx, node, ex)
        return self._client[2]

    def _call(self, client, request, timeout: float, what: str):
        # Parameter sets and resets are idempotent: a lost answer is asked for again.
        from fm_planner_ros.services import ServiceError, call_service
        try:
            return call_service(self._client[3], client, request, timeout,
                                resend_after=RESEND_AFTER, what=what)
        except ServiceError as e:
            raise KeptPlannerError(f'planner {e}') from e

    def _close_client(self) -> None:
        import rclpy
        if self._client is not None:
            _, ctx, node, ex = self._client
            ex.shutdown()
            node.destroy_node()
            rclpy.try_shutdown(context=ctx)
        self._client = None

    def stop(self) -> None:
        if self._sup is not None:
            self._sup.stop_all()
        self._sup, self._key = None, None
        self._close_client()
