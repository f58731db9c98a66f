"""fm_planner_core stays pure: no rclpy, no ament_index, no other FM-Planner package."""

import ast
from pathlib import Path

PKG = Path(__file__).resolve().parents[1] / 'fm_planner_core'
FORBIDDEN = ('rclpy', 'ament_index_python', 'fm_planner_llm', 'fm_planner_ros',
             'fm_planner_server', 'fm_planner_exec', 'fm_planner_sim', 'fm_planner_vision',
             'fm_planner_bringup', 'fm_planner_msgs')


def test_core_imports_nothing_of_ros_or_other_packages():
    bad = []
    for f in sorted(PKG.rglob('*.py')):
        for node in ast.walk(ast.parse(f.read_text())):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            bad += [f'{f.relative_to(PKG)}: {n}' for n in names
                    if n.split('.')[0] in FORBIDDEN]
    assert not bad, bad
