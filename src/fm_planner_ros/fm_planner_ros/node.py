"""``run_node()``: the one spin/shutdown block of every node's ``main()``,
``forward_python_logging()``: the pure-Python packages' log records in a node's log, and
``FmpNode``: the node base class (QoS event warnings that a lockstep run can turn off)."""

from __future__ import annotations

import logging
import os
import sys
import threading
from typing import Callable

import rclpy
import rclpy.executors
from rclpy._rclpy_pybind11 import RCLError
from rclpy.event_handler import PublisherEventCallbacks, SubscriptionEventCallbacks
from rclpy.executors import (ExternalShutdownException, MultiThreadedExecutor,
                             SingleThreadedExecutor)
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.type_description_service import START_TYPE_DESCRIPTION_SERVICE_PARAM

#: Set to ``0`` to create publishers and subscriptions without rclpy's default QoS event
#: handlers (the "incompatible QoS / type" warnings). Each handler is a waitable that
#: every wake of the executor adds to its wait set: they were 40 % of the CPU a node
#: spends per message (0.54 -> 0.33 ms, a node with 5 subscriptions and 5 publishers).
#: Lockstep missions set it for their processes: they wake for every /clock tick, on a
#: topology whose QoS the tests fix. Anything else keeps the warnings.
QOS_EVENTS_ENV = 'FMP_QOS_EVENT_WARNINGS'


def qos_events_from_env() -> bool:
    """Whether new publishers and subscriptions get rclpy's default QoS event handlers."""
    return os.environ.get(QOS_EVENTS_ENV, '1') != '0'


#: Set to ``events`` to spin single-threaded nodes (:func:`run_node` with one thread,
#: :class:`~fm_planner_ros.spinner.BackgroundSpinner`) with rclpy's EventsExecutor
#: (``rclpy.experimental``, written in C++) instead of its default executor, which
#: rebuilds its wait set in Python at every wake: 0.85 ms of CPU per message received
#: against 0.2 ms (1,000 /clock messages to a node with one subscription, dev machine),
#: and a sim-time timer costs the same. Lockstep missions set it for their processes
#: (their planner and runner wake about 250 times a mission). Anything else keeps the
#: default executor: the EventsExecutor is experimental in Jazzy.
EXECUTOR_ENV = 'FMP_EXECUTOR'


def events_executor_from_env() -> bool:
    """Whether :data:`EXECUTOR_ENV` asks for the EventsExecutor."""
    return os.environ.get(EXECUTOR_ENV, '') == 'events'


def single_threaded_executor(context=None, events: bool | None = None):
    """rclpy's SingleThreadedExecutor, or its EventsExecutor where ``events`` is true
    (None: as :data:`EXECUTOR_ENV` says). Spin either one with ``spin_once`` (as
    :func:`spin_until_shutdown` does): the EventsExecutor's ``spin()`` of the Jazzy
    wheels ran no callback here and kept a core busy."""
    if events_executor_from_env() if events is None else events:
        from rclpy.experimental import EventsExecutor
        return EventsExecutor(context=context)
    return SingleThreadedExecutor(context=context)


def spin_until_shutdown(executor) -> None:
    """Spin ``executor`` until its context shuts down (Ctrl-C): ``spin()`` for rclpy's
    own executors, ``spin_once`` in a loop for the EventsExecutor (see
    :func:`single_threaded_executor`)."""
    if isinstance(executor, rclpy.executors.Executor):
        executor.spin()
        return
    failures = 0
    while executor.context.ok():
        try:
            executor.spin_once(timeout_sec=0.1)
            failures = 0
        except Exception:  # noqa: BLE001 - see below
            # A SIGINT that shuts the context down during spin_once makes the
            # EventsExecutor raise (RuntimeError "Unable to convert call argument"): 4
            # executors of 1,240 missions exited 1 after their flight. A clean stop. The
            # same error came with the context still up (5 of 1,240 missions, at their
            # SIGINT too: the shutdown lands a moment later), so one more spin decides;
            # an error that repeats is real.
            if not executor.context.ok():
                return
            failures += 1
            if failures >= SPIN_FAILURES_FATAL:
                raise


#: spin_once errors in a row, the context still up, that end :func:`spin_until_shutdown`.
SPIN_FAILURES_FATAL = 3


class FmpNode(Node):
    """An rclpy node whose publishers and subscriptions skip rclpy's default QoS event
    handlers when :data:`QOS_EVENTS_ENV` is ``0`` (callbacks passed explicitly stay).
    The choice is made per process, once, when the node is built: it covers the
    entities rclpy creates itself too (``/parameter_events``, the sim-time ``/clock``
    subscription). ``qos_event_warnings`` (None: the environment's) decides for this node
    alone (a process that builds nodes of several runs, e.g. the mission runner)."""

    def __init__(self, node_name: str, *, qos_event_warnings: bool | None = None,
                 parameter_services: bool | None = None, **kwargs):
        self._fmp_qos_events = (qos_events_from_env() if qos_event_warnings is None
                                else bool(qos_event_warnings))
        if not self._fmp_qos_events:
            # A lean node (lockstep): no parameter services (six of them) and no
            # ~/get_type_description unless asked for (``parameter_services=True``, e.g.
            # the kept planner is set through them). Every service is one more entity the
            # executor walks on every wake: the executor node had 9 services of 18
            # entities.
            kwargs.setdefault('start_parameter_services', bool(parameter_services))
            overrides = list(kwargs.pop('parameter_overrides', None) or [])
            overrides.append(Parameter(START_TYPE_DESCRIPTION_SERVICE_PARAM, value=False))
            kwargs['parameter_overrides'] = overrides
        super().__init__(node_name, **kwargs)

    def create_publisher(self, *args, event_callbacks=None, **kwargs):
        if event_callbacks is None and not self._fmp_qos_events:
            event_callbacks = PublisherEventCallbacks(use_default_callbacks=False)
        return super().create_publisher(*args, event_callbacks=event_callbacks, **kwargs)

    def create_subscription(self, *args, event_callbacks=None, **kwargs):
        if event_callbacks is None and not self._fmp_qos_events:
            event_callbacks = SubscriptionEventCallbacks(use_default_callbacks=False)
        return super().create_subscription(*args, event_callbacks=event_callbacks, **kwargs)


def run_node(factory: Callable[[], object], name: str, args=None,
             threads: int | Callable[[object], int] = 1,
             fatal: tuple[type[BaseException], ...] = (ValueError,),
             on_exit: Callable[[object], int | None] | None = None,
             until: Callable[[object], bool] | None = None,
             abandon_busy_threads: bool = False) -> int:
    """Initialise rclpy, build the node, spin until Ctrl-C / shutdown, clean up.

    Args:
        factory: builds the node (after ``rclpy.init``).
        name: the node's name, for the start-up error line.
        args: command-line arguments (``--ros-args ...``); None = ``sys.argv``.
        threads: executor threads; 1 = a single-threaded executor (rclpy's
            EventsExecutor where :data:`EXECUTOR_ENV` asks for it). Nodes whose callback
            groups must not block each other use several. A callable is asked
            with the built node (e.g. the executor in lockstep: one thread, since
            rclpy's multi-threaded executor wakes a sim-time timer up to tens of ms
            late, 4.3 ms median / 63 ms p90 against 0.9 / 1.2 ms single-threaded).
        fatal: exceptions of the factory that mean "bad configuration": reported in
            one line, exit status 2 or the exception's int ``code`` (anything else
            propagates with its traceback).
        on_exit: called with the node after spinning ends, before it is destroyed
            (e.g. the recorder closes its file and prints its summary); an int it
            returns is the exit status.
        until: spin only until ``until(node)`` is true (e.g. a replay finished).
        abandon_busy_threads: after the clean-up, threads still running (a planner query
            abandoned at its deadline or at shutdown, computing inside torch) are left
            behind: the process exits at once (``os._exit``, buffers flushed). The
            interpreter's finalisation would stop them inside a C call, which aborted the
            planner (SIGABRT) when a mission ended while it planned. Only for processes
            (the node's console script), never in-process.

    Returns:
        The process exit status (0 after a clean shutdown).
    """
    rclpy.init(args=args)
    try:
        node = factory()
    except fatal as exc:
        rclpy.logging.get_logger(name).fatal(f'cannot start: {exc}')
        print(f'{name}: cannot start: {exc}', file=sys.stderr, flush=True)
        rclpy.try_shutdown()
        code = getattr(exc, 'code', 2)
        return code if isinstance(code, int) and code > 0 else 2
    n_threads = threads(node) if callable(threads) else threads
    executor = MultiThreadedExecutor(num_threads=n_threads) if n_threads > 1 \
        else single_threaded_executor()
    executor.add_node(node)
    code = 0
    try:
        if until is None:
            spin_until_shutdown(executor)
        else:
            while rclpy.ok() and not until(node):
                executor.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RCLError:
        # A SIGINT can shut the context down while spin() builds its next wait set; rclpy
        # then raises this instead of ExternalShutdownException. A clean stop all the same
        # (it gave the executor exit code 1 in two tests of a loaded full run).
        if rclpy.ok():
            raise
    finally:
        executor.shutdown(timeout_sec=1.0)
        if on_exit is not None:
            code = on_exit(node) or 0
        node.destroy_node()
        rclpy.try_shutdown()
    busy = [t.name for t in threading.enumerate()
            if t is not threading.main_thread() and t.is_alive()]
    if abandon_busy_threads and busy:
        print(f'{name}: exiting with busy threads left behind: {", ".join(busy)}',
              file=sys.stderr, flush=True)
        logging.shutdown()
        sys.stdout.flush()
        os._exit(code)
    return code


#: Loggers of the pure-Python packages (they log with :mod:`logging`, never rclpy).
CORE_LOGGERS = ('fm_planner_core', 'fm_planner_llm')


class _RosLogHandler(logging.Handler):
    """Passes records on to an rclpy logger at the matching severity."""

    def __init__(self, ros_logger, level: int):
        super().__init__(level)
        self.ros_logger = ros_logger

    def emit(self, record: logging.LogRecord) -> None:
        try:
            text = f'[{record.name}] {record.getMessage()}'
        except Exception:  # noqa: BLE001 - a bad format string must not break a node
            self.handleError(record)
            return
        # rclpy fixes a call site's severity: one call site per level.
        if record.levelno >= logging.ERROR:
            self.ros_logger.error(text)
        elif record.levelno >= logging.WARNING:
            self.ros_logger.warning(text)
        elif record.levelno >= logging.INFO:
            self.ros_logger.info(text)
        else:
            self.ros_logger.debug(text)


def forward_python_logging(ros_logger, names: tuple[str, ...] = CORE_LOGGERS,
                           level: int = logging.WARNING) -> Callable[[], None]:
    """Send records of the ``names`` loggers (and their children) at ``level`` and above
    to ``ros_logger`` (a node's ``get_logger()``), so they reach the console and
    /rosout with the node's name; returns the function that undoes it.

    Without it they would only reach stderr, bare, through :mod:`logging`'s last-resort
    handler (e.g. ``llm_openai``'s "the server rejected the grammar" error).
    """
    handler = _RosLogHandler(ros_logger, level)
    loggers = [logging.getLogger(n) for n in names]
    for lg in loggers:
        lg.addHandler(handler)    # the loggers' own levels still apply first

    def remove() -> None:
        for lg in loggers:
            lg.removeHandler(handler)
    return remove
