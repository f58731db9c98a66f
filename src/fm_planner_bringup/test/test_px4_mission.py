"""The whole mission on a real PX4 SITL: ``mission --autopilot px4-sitl``.

Camera (rendering from PX4's ground truth), detector, planner, executor, recorder and
PX4 (``fm_planner_sim px4_vehicle``: SITL on emulated motion capture), judged from
PX4's ground truth against the true boxes. Skipped without ``$FMP_PX4_SITL``.
"""

import math

import pytest
import yaml

from fm_planner_bringup.mission import MissionOptions, build_processes, run_mission


def _need_px4():
    from fm_planner_sim.px4_sitl import unavailable_reason
    why = unavailable_reason()
    if why:
        pytest.skip(why)


def test_px4_mission_graph_points_the_executor_at_its_px4(tmp_path):
    _need_px4()
    opt = MissionOptions(scenario='s2', planner='astar', autopilot='px4-sitl')
    specs, info = build_processes(opt, tmp_path)
    vehicle = specs[0]
    assert vehicle.name == 'vehicle' and str(vehicle.cmd[0]).endswith('px4_vehicle')
    inst = int(vehicle.cmd[vehicle.cmd.index('--instance') + 1])
    params = yaml.safe_load((tmp_path / 'mission_params.yaml').read_text())
    ex = params['executor']['ros__parameters']
    assert ex['connection'] == f'udpin:127.0.0.1:{14540 + inst}'
    assert ex['target_system'] == inst + 1
    assert ex['local_origin_enu'] == [0.0, 6.0, 0.0]       # S2 is flown from (0, 6)
    assert params['obstacle_detector']['ros__parameters']['pose_topic'] == 'mocap/pose'
    executor = next(s for s in specs if s.name == 'executor')
    assert any(str(c).endswith('px4_sitl.yaml') for c in executor.cmd)


def test_px4_needs_real_time(tmp_path):
    _need_px4()
    with pytest.raises(ValueError, match='real time'):
        build_processes(MissionOptions(autopilot='px4-sitl', speed_factor=4.0), tmp_path)


@pytest.mark.px4
@pytest.mark.e2e
@pytest.mark.slow
def test_px4_s1_mission_with_camera_and_detector(tmp_path):
    _need_px4()
    r = run_mission(MissionOptions(scenario='s1', planner='astar', autopilot='px4-sitl',
                                   out_dir=str(tmp_path), timeout=300.0, quiet=True))
    assert r['outcome'] == 'SUCCESS', (r['outcome'], r['reason'])
    # PX4's ground truth: the body never touched a true box.
    assert r['min_clearance'] > 0.0, r['min_clearance']
    end = r['flown'][-1]
    assert math.hypot(end[0] - 0.0, end[1] + 7.0) <= 1.0, end
