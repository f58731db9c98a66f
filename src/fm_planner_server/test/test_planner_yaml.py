"""Defaults live in one place: planner.yaml and the declared parameters follow the schemas."""

from pathlib import Path

import pytest
import yaml

from fm_planner_core.params import defaults
from fm_planner_core.planning import available_planners
from fm_planner_core.server import SERVER_PARAMS, backend_schemas

CONFIG = Path(__file__).resolve().parents[1] / 'config' / 'planner.yaml'


def _flatten(d, prefix=''):
    out = {}
    for k, v in d.items():
        name = f'{prefix}.{k}' if prefix else k
        if isinstance(v, dict):
            out.update(_flatten(v, name))
        else:
            out[name] = v
    return out


def expected() -> dict:
    exp = defaults(SERVER_PARAMS)
    for pid, schema in backend_schemas(available_planners()).items():
        exp.update({f'{pid}.{k}': v for k, v in defaults(schema).items()})
    return exp


def test_planner_yaml_agrees_with_the_schemas():
    values = _flatten(yaml.safe_load(CONFIG.read_text())['/**']['ros__parameters'])
    exp = expected()
    unknown = sorted(set(values) - set(exp))
    assert not unknown, f'planner.yaml sets parameters no schema declares: {unknown}'
    wrong = {k: (v, exp[k]) for k, v in values.items() if v != exp[k]}
    assert not wrong, f'planner.yaml disagrees with the schema defaults: {wrong}'
    missing = sorted(p.name for p in SERVER_PARAMS if p.name not in values)
    assert not missing, f'planner.yaml lacks server parameters: {missing}'


@pytest.mark.node
def test_the_server_declares_exactly_the_schemas(rclpy_context):
    from fm_planner_server.planner_server import PlannerServer
    node = PlannerServer(context=rclpy_context, parameter_overrides=[])
    try:
        declared = {n for n in node._parameters if n not in ('use_sim_time',
                                                             'start_type_description_service')}
        assert declared == set(expected())
        d = node.describe_parameters(['astar.cells', 'timeout'])
        assert d[0].integer_range[0].to_value == 2000
        assert d[1].floating_point_range[0].from_value == pytest.approx(0.001)
        # A run-time change outside the range or the choices is refused with a reason.
        from rclpy.parameter import Parameter
        r = node.set_parameters([Parameter('astar.connectivity', value=6)])[0]
        assert not r.successful and 'one of' in r.reason
        r = node.set_parameters([Parameter('default_planner', value='nope')])[0]
        assert not r.successful and 'default_planner' in r.reason
        assert node.set_parameters([Parameter('astar.cells', value=40)])[0].successful
        assert node.params.prefixed('astar')['cells'] == 40
    finally:
        node.destroy_node()
