"""A background spinner for tools and tests that need a node spinning beside their own code."""

from __future__ import annotations

import threading

import rclpy

from .node import single_threaded_executor


class BackgroundSpinner:
    """Spins ``nodes`` on a daemon thread until :meth:`stop` (or the ``with`` block ends).

    Args:
        *nodes: rclpy nodes (all of one context).
        context: their context (None = the default one).
        period: how often the thread checks for stop [s].
        events: spin with rclpy's EventsExecutor (None: as ``FMP_EXECUTOR`` says; see
            :func:`fm_planner_ros.node.single_threaded_executor`).
    """

    def __init__(self, *nodes, context=None, period: float = 0.05,
                 events: bool | None = None):
        self.executor = single_threaded_executor(context=context, events=events)
        for n in nodes:
            self.executor.add_node(n)
        self._period = float(period)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name='fmp-spinner', daemon=True)
        self._thread.start()

    def _run(self) -> None:
        ctx = self.executor.context
        while not self._stop.is_set() and ctx.ok():
            try:
                self.executor.spin_once(timeout_sec=self._period)
            except (rclpy.executors.ExternalShutdownException, KeyboardInterrupt):
                break
            except Exception:  # noqa: BLE001 - context torn down under us at shutdown
                if self._stop.is_set() or not ctx.ok():
                    break
                raise

    def add_node(self, node) -> None:
        self.executor.add_node(node)

    def stop(self) -> None:
        self._stop.set()
        try:
            self.executor.wake()    # not a whole period later: every mission stops two
        except Exception:  # noqa: BLE001 - the context may be shut down already
            pass
        self._thread.join(timeout=2.0)
        self.executor.shutdown(timeout_sec=1.0)

    def __enter__(self) -> 'BackgroundSpinner':
        return self

    def __exit__(self, *exc) -> None:
        self.stop()
