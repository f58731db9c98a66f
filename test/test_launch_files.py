"""The launch files only declare things that exist: executables, params files, parameters.

launch/launch_ros are not installable here, so the launch files are read with `ast`
(they are plain declarations: Node(package=..., executable=..., parameters=[...])).
Each referenced node is then started from the install space with those params files, and
its declared parameters are listed over DDS (rcl_interfaces/ListParameters): every key the
launch file or its YAML files set must be one the node declares.
"""

from __future__ import annotations

import ast
import time
from pathlib import Path

import pytest
import yaml

from fm_planner_ros.testing import executable

ROOT = Path(__file__).resolve().parents[1]
LAUNCH_DIR = ROOT / 'src' / 'fm_planner_bringup' / 'launch'
LAUNCH_FILES = sorted(LAUNCH_DIR.glob('*.launch.py'))
MISSION_NODES = ('camera', 'obstacle_detector', 'planner', 'executor', 'recorder')


def _const(node):
    return node.value if isinstance(node, ast.Constant) else None


def parse_launch(path: Path) -> list[dict]:
    """Node declarations of a launch file: package, executable, name, params files, dicts."""
    tree = ast.parse(path.read_text())
    nodes = []
    for call in ast.walk(tree):
        if not (isinstance(call, ast.Call) and getattr(call.func, 'id', '') == 'Node'):
            continue
        kw = {k.arg: k.value for k in call.keywords}
        decl = {'package': _const(kw['package']), 'executable': _const(kw['executable']),
                'name': _const(kw.get('name')) if 'name' in kw else None,
                'files': [], 'dicts': [], 'arguments': []}
        for item in getattr(kw.get('parameters'), 'elts', []):
            if isinstance(item, ast.Call) and getattr(item.func, 'id', '') == '_cfg':
                decl['files'].append((_const(item.args[0]), _const(item.args[1])))
            elif isinstance(item, ast.Name):  # a variable bound to _cfg(...) above
                for assign in ast.walk(tree):
                    if (isinstance(assign, ast.Assign) and assign.targets[0].id == item.id
                            and isinstance(assign.value, ast.Call)):
                        a = assign.value.args
                        decl['files'].append((_const(a[0]), _const(a[1])))
            elif isinstance(item, ast.Dict):
                decl['dicts'].append([_const(k) for k in item.keys])
        for a in getattr(kw.get('arguments'), 'elts', []):
            if _const(a) is not None and str(_const(a)).startswith('--'):
                decl['arguments'].append(_const(a))
        nodes.append(decl)
    return nodes


def _flatten(d: dict, prefix: str = '') -> set[str]:
    out = set()
    for k, v in d.items():
        key = f'{prefix}{k}'
        if isinstance(v, dict):
            out |= _flatten(v, key + '.')
        else:
            out.add(key)
    return out


def yaml_keys(path: Path, node_name: str) -> set[str]:
    """Parameter names a params file sets for a node (its own section and /**)."""
    data = yaml.safe_load(path.read_text()) or {}
    keys = set()
    for section, body in data.items():
        if section in (node_name, f'/{node_name}', '/**') and body:
            keys |= _flatten(body.get('ros__parameters', {}))
    return keys


def src_config(pkg: str, name: str) -> Path:
    return ROOT / 'src' / pkg / 'config' / name


@pytest.mark.parametrize('launch', LAUNCH_FILES, ids=lambda p: p.name)
def test_launch_file_references_exist(launch):
    nodes = parse_launch(launch)
    assert nodes, f'{launch.name} declares no nodes'
    for n in nodes:
        assert executable(n['package'], n['executable']).exists()
        for pkg, name in n['files']:
            assert src_config(pkg, name).is_file(), f'{launch.name}: {pkg}/config/{name} missing'


def test_vehicle_arguments_exist():
    import subprocess
    helptext = subprocess.run([str(executable('fm_planner_sim', 'vehicle')), '--help'],
                              capture_output=True, text=True, timeout=60).stdout
    for launch in LAUNCH_FILES:
        for n in parse_launch(launch):
            if n['executable'] == 'vehicle':
                for flag in n['arguments']:
                    assert flag in helptext, f'{launch.name}: vehicle has no {flag}'


def _declared_parameters(processes, pkg, exe, name, files, rclpy_context):
    """Start a node with params files and list what it declares (over DDS)."""
    from rcl_interfaces.srv import ListParameters
    from fm_planner_ros.services import call_service
    import rclpy
    args = [executable(pkg, exe), '--ros-args']
    for f in files:
        args += ['--params-file', f]
    proc = processes.start(args, name=f'{name}-{int(time.time() * 1000) % 100000}')
    node = rclpy.create_node('launch_check', context=rclpy_context)
    try:
        client = node.create_client(ListParameters, f'/{name}/list_parameters')
        end = time.monotonic() + 45.0
        while not client.wait_for_service(timeout_sec=0.5):
            assert proc.poll() is None, f'{name} exited:\n{processes.log(proc)[-3000:]}'
            assert time.monotonic() < end, f'{name} never offered list_parameters'
        ex = rclpy.executors.SingleThreadedExecutor(context=rclpy_context)
        ex.add_node(node)
        res = call_service(ex, client, ListParameters.Request(), 20.0, resend_after=3.0)
        return set(res.result.names)
    finally:
        node.destroy_node()
        processes.stop(proc)


@pytest.mark.node
def test_launch_parameters_are_declared_by_the_nodes(processes, rclpy_context):
    """Every parameter set by a launch file, its YAML files or the mission config exists."""
    wanted: dict[tuple, dict] = {}
    for launch in LAUNCH_FILES:
        for n in parse_launch(launch):
            if n['executable'] in ('vehicle', 'px4_vehicle'):
                continue            # command-line flags, no ROS parameters
            key = (n['package'], n['executable'], n['name'] or n['executable'])
            entry = wanted.setdefault(key, {'files': set(), 'keys': {}})
            for pkg, fname in n['files']:
                path = src_config(pkg, fname)
                entry['files'].add(str(path))
                for k in yaml_keys(path, key[2]):
                    entry['keys'].setdefault(k, f'{launch.name}: {pkg}/config/{fname}')
            for d in n['dicts']:
                for k in d:
                    entry['keys'].setdefault(k, f'{launch.name}: inline parameters')
    # The mission runner passes the same config file plus per-run values.
    from fm_planner_bringup.mission import MissionOptions, mission_overrides
    from fm_planner_core.scenarios import load_scenario
    mission_cfg = src_config('fm_planner_bringup', 'sim_mission.yaml')
    overrides = mission_overrides(MissionOptions(), load_scenario('s2'), 14540, Path('/tmp'))
    for key, entry in wanted.items():
        if key[2] in MISSION_NODES:
            for k in yaml_keys(mission_cfg, key[2]):
                entry['keys'].setdefault(k, 'sim_mission.yaml')
            for k in overrides.get(key[2], {}):
                entry['keys'].setdefault(k, 'mission.py per-run values')
    assert {k[2] for k in wanted} >= set(MISSION_NODES)
    for (pkg, exe, name), entry in sorted(wanted.items()):
        declared = _declared_parameters(processes, pkg, exe, name, sorted(entry['files']),
                                        rclpy_context)
        missing = {k: src for k, src in entry['keys'].items() if k not in declared}
        assert not missing, f'{pkg}/{exe} does not declare {missing}'
