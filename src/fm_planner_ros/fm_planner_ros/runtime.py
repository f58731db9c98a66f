"""Process helpers for the tools that start nodes (mission runner, benchmarks, tests)."""

from __future__ import annotations

import socket
from pathlib import Path


def executable(pkg: str, exe: str) -> Path:
    """Path of a node executable as `ros2 run <pkg> <exe>` would find it."""
    from ament_index_python.packages import get_package_prefix
    path = Path(get_package_prefix(pkg)) / 'lib' / pkg / exe
    if not path.exists():
        raise FileNotFoundError(f'{path} is not installed; run `make build`')
    return path


def free_udp_port() -> int:
    """A UDP port on 127.0.0.1 that is free right now (for a MAVLink link)."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]
