"""``run_node()``: the one spin/shutdown block of every node's ``main()``."""

from __future__ import annotations

import sys
from typing import Callable

import rclpy
from rclpy.executors import (ExternalShutdownException, MultiThreadedExecutor,
                             SingleThreadedExecutor)


def run_node(factory: Callable[[], object], name: str, args=None, threads: int = 1,
             fatal: tuple[type[BaseException], ...] = (ValueError,),
             on_exit: Callable[[object], int | None] | None = None,
             until: Callable[[object], bool] | None = None) -> int:
    """Initialise rclpy, build the node, spin until Ctrl-C / shutdown, clean up.

    Args:
        factory: builds the node (after ``rclpy.init``).
        name: the node's name, for the start-up error line.
        args: command-line arguments (``--ros-args ...``); None = ``sys.argv``.
        threads: executor threads; 1 = a single-threaded executor. Nodes whose
            callback groups must not block each other use several.
        fatal: exceptions of the factory that mean "bad configuration": reported in
            one line, exit status 2 or the exception's int ``code`` (anything else
            propagates with its traceback).
        on_exit: called with the node after spinning ends, before it is destroyed
            (e.g. the recorder closes its file and prints its summary); an int it
            returns is the exit status.
        until: spin only until ``until(node)`` is true (e.g. a replay finished).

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
    executor = MultiThreadedExecutor(num_threads=threads) if threads > 1 \
        else SingleThreadedExecutor()
    executor.add_node(node)
    code = 0
    try:
        if until is None:
            executor.spin()
        else:
            while rclpy.ok() and not until(node):
                executor.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        executor.shutdown(timeout_sec=1.0)
        if on_exit is not None:
            code = on_exit(node) or 0
        node.destroy_node()
        rclpy.try_shutdown()
    return code
