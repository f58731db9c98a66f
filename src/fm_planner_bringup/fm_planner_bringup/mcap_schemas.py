"""ROS 2 message definitions for MCAP schemas, in rosbag2's (``ros2`` profile) layout.

:func:`message_definition` gives the full ``ros2msg`` schema text of a type, resolved
recursively from the installed ``share/<pkg>/msg/*.msg`` files (ament index), in the
layout rosbag2's LocalMessageDefinitionSource writes: the root .msg text, then each
dependency once (depth-first, first use) as ``\\n`` + 80 ``=`` + ``\\nMSG: pkg/Type\\n`` + text.

Also home of :class:`McapIoError`, the base of the typed failures of the MCAP modules
(:mod:`.mcap_qos`, :mod:`.mcap_writer`, :mod:`.mcap_recover`). No rclpy.
"""

from __future__ import annotations

import re
import threading
from pathlib import Path
from typing import Callable, Dict, List

SCHEMA_ENCODING = 'ros2msg'

PRIMITIVE_TYPES = frozenset({
    'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16', 'uint16',
    'int32', 'uint32', 'int64', 'uint64', 'string', 'wstring',
})


class McapIoError(Exception):
    """Base class of the typed failures of this module."""


class SchemaError(McapIoError):
    """A message type whose definition cannot be resolved from the installed .msg files."""

    def __init__(self, type_name: str, reason: str):
        super().__init__(f'cannot resolve message definition of {type_name!r}: {reason}')
        self.type_name = type_name
        self.reason = reason


def normalize_type_name(type_name: str) -> tuple[str, str]:
    """Split ``pkg/msg/Type`` or ``pkg/Type`` into ``(pkg, Type)``; raises SchemaError."""
    parts = type_name.strip().split('/')
    if len(parts) == 3 and parts[1] == 'msg':
        pkg, name = parts[0], parts[2]
    elif len(parts) == 2:
        pkg, name = parts
    else:
        raise SchemaError(type_name, 'expected "pkg/msg/Type" (services/actions are not topics)')
    if not re.fullmatch(r'[A-Za-z][A-Za-z0-9_]*', pkg) or \
            not re.fullmatch(r'[A-Za-z][A-Za-z0-9_]*', name):
        raise SchemaError(type_name, 'not a valid ROS type name')
    return pkg, name


def _default_msg_file(pkg: str, name: str) -> Path:
    from ament_index_python.packages import (PackageNotFoundError,
                                             get_package_share_directory)
    try:
        share = get_package_share_directory(pkg)
    except PackageNotFoundError:
        raise SchemaError(f'{pkg}/msg/{name}', f'package {pkg!r} is not in the ament index '
                          '(is the workspace sourced?)') from None
    path = Path(share) / 'msg' / f'{name}.msg'
    if not path.is_file():
        raise SchemaError(f'{pkg}/msg/{name}', f'{path} does not exist')
    return path


def msg_dependencies(text: str, pkg: str) -> List[str]:
    """Non-primitive field types of a .msg text as ``pkg/Type``, in order of first use."""
    deps: List[str] = []
    for raw in text.splitlines():
        line = raw.split('#', 1)[0].strip()
        if not line:
            continue
        tokens = line.split()
        if len(tokens) < 2:
            continue
        ftype = tokens[0]
        rest = line[len(ftype):].strip()
        # constants ("int32 FOO=1") are primitive by definition
        if re.match(r'^[A-Za-z0-9_]+\s*=', rest):
            continue
        base = re.sub(r'\[.*\]$', '', ftype)           # arrays: T[], T[3], T[<=3]
        base = re.sub(r'<=\d+$', '', base)              # bounded strings: string<=10
        if base in PRIMITIVE_TYPES:
            continue
        if '/' in base:
            dpkg, dname = normalize_type_name(base)
        elif base == 'Header':
            dpkg, dname = 'std_msgs', 'Header'
        else:
            dpkg, dname = pkg, base
        dep = f'{dpkg}/{dname}'
        if dep not in deps:
            deps.append(dep)
    return deps


_DEF_CACHE: Dict[str, str] = {}
_DEF_LOCK = threading.Lock()


def message_definition(type_name: str,
                       msg_file: Callable[[str, str], Path] = _default_msg_file) -> str:
    """Full ``ros2msg`` definition of ``pkg/msg/Type`` with every nested type appended.

    ``msg_file(pkg, Type)`` finds a .msg file (default: the ament index). Raises SchemaError
    when any type in the tree is missing.
    """
    pkg, name = normalize_type_name(type_name)
    key = f'{pkg}/msg/{name}'
    if msg_file is _default_msg_file:
        with _DEF_LOCK:
            if key in _DEF_CACHE:
                return _DEF_CACHE[key]
    seen = {f'{pkg}/{name}'}

    def load(p: str, n: str) -> str:
        try:
            return Path(msg_file(p, n)).read_text()
        except SchemaError as exc:
            raise SchemaError(key, exc.reason) from None
        except OSError as exc:
            raise SchemaError(key, f'reading {p}/msg/{n}.msg: {exc}') from None

    def append(p: str, n: str) -> str:
        text = load(p, n)
        out = text
        for dep in msg_dependencies(text, p):
            if dep in seen:
                continue
            seen.add(dep)
            dp, dn = dep.split('/')
            out += '\n' + '=' * 80 + f'\nMSG: {dep}\n' + append(dp, dn)
        return out

    result = append(pkg, name)
    if msg_file is _default_msg_file:
        with _DEF_LOCK:
            _DEF_CACHE[key] = result
    return result
