"""``run_node()``: the one spin/shutdown block of every node's ``main()``."""

from __future__ import annotations

import sys
from typing import Callable

import rclpy
from rclpy.executors import (ExternalShutdownException, MultiThreadedExecutor,
                             SingleThreadedExecutor)


def run_node(factory: Callable[[], object], name: str, args=None, threads: int = 1,
             fatal: tuple[type[BaseException], ...] = (ValueError,)) -> int:
    """Initialise rclpy, build the node, spin until Ctrl-C / shutdown, clean up.

    Args:
        factory: builds the node (after ``rclpy.init``).
        name: the node's name, for the start-up error line.
        args: command-line arguments (``--ros-args ...``); None = ``sys.argv``.
        threads: executor threads; 1 = a single-threaded executor. Nodes whose
            callback groups must not block each other use several.
        fatal: exceptions of the factory that mean "bad configuration": reported in
            one line, exit status 2 (anything else propagates with its traceback).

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
        return 2
    executor = MultiThreadedExecutor(num_threads=threads) if threads > 1 \
        else SingleThreadedExecutor()
    executor.add_node(node)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        executor.shutdown(timeout_sec=1.0)
        node.destroy_node()
        rclpy.try_shutdown()
    return 0
