"""Message <-> core conversions: round trips, headings, and malformed messages."""

import math

import pytest

pytest.importorskip('rclpy')

from fm_planner_core.frames import yaw_from_quat  # noqa: E402
from fm_planner_core.geometry import Box  # noqa: E402
from fm_planner_msgs.msg import ObstacleArray  # noqa: E402

from fm_planner_ros.conversions import (ConversionError, check_frame,  # noqa: E402
                                        obstacle_from_msg, obstacle_to_msg,
                                        obstacles_from_msg, obstacles_to_msg,
                                        path_from_msg, path_to_msg, point_to_pose,
                                        pose_to_point, stamp_ns, stamp_s, time_from_ns)


def test_pose_round_trip_and_yaw():
    msg = point_to_pose((1.0, -2.0, 0.5), 'map', yaw=0.7)
    assert msg.header.frame_id == 'map'
    assert pose_to_point(msg) == (1.0, -2.0, 0.5)
    o = msg.pose.orientation
    assert yaw_from_quat((o.w, o.x, o.y, o.z)) == pytest.approx(0.7)


def test_path_round_trip_and_headings():
    pts = [(0.0, 0.0, 0.5), (1.0, 0.0, 0.5), (1.0, 1.0, 0.5), (1.0, 1.0, 0.5)]
    msg = path_to_msg(pts, 'map')
    assert msg.header.frame_id == 'map' and len(msg.poses) == 4
    assert path_from_msg(msg) == pts
    yaws = [yaw_from_quat((p.pose.orientation.w, p.pose.orientation.x, p.pose.orientation.y,
                           p.pose.orientation.z)) for p in msg.poses]
    # faces east, then north; a repeated last point keeps the previous heading
    assert yaws == pytest.approx([0.0, math.pi / 2, math.pi / 2, math.pi / 2])
    assert all(p.header.frame_id == 'map' for p in msg.poses)
    assert path_from_msg(path_to_msg([], 'map')) == []


def test_obstacles_round_trip():
    boxes = [Box((0.0, -1.5, 0.5), (1.0, 1.0, 1.0), id='o1'),
             Box((1.0, 2.0, 0.6), (0.5, 0.4, 1.2), id='chair_3', label='chair', confidence=0.5)]
    msg = obstacles_to_msg(boxes, 'map')
    assert msg.header.frame_id == 'map'
    back = obstacles_from_msg(msg, 'map')
    assert back[0] == boxes[0]
    assert back[1].size == pytest.approx(boxes[1].size) and back[1].label == 'chair'
    assert back[1].confidence == pytest.approx(0.5)


def test_unnamed_obstacles_get_ids():
    o = obstacle_to_msg(Box((0, 0, 0.5)))
    o.id, o.label = '', ''
    b = obstacle_from_msg(o, 4)
    assert b.id == 'obstacle_4' and b.label == 'box'


@pytest.mark.parametrize('field,value', [('center.x', math.nan), ('size.y', math.inf),
                                         ('size.z', 0.0), ('size.x', -1.0)])
def test_malformed_obstacles(field, value):
    msg = obstacles_to_msg([Box((0, 0, 0.5), id='a'), Box((1, 1, 0.5), id='b')])
    part, attr = field.split('.')
    setattr(getattr(msg.obstacles[1], part), attr, value)
    with pytest.raises(ConversionError, match="obstacle 1 \\('b'\\)"):
        obstacles_from_msg(msg)


def test_frames():
    msg = obstacles_to_msg([], 'odom')
    with pytest.raises(ConversionError, match='odom'):
        obstacles_from_msg(msg, 'map')
    assert obstacles_from_msg(ObstacleArray(), 'map') == []   # empty frame = planning frame
    check_frame('', 'map', 'start')
    check_frame('map', 'map', 'start')
    with pytest.raises(ConversionError):
        check_frame('base_link', 'map', 'start')
    assert issubclass(ConversionError, ValueError)


def test_plan_report_to_msg_and_to_a_json_dict():
    import json
    from fm_planner_core.planning import ErrorCode, PlanReport
    from fm_planner_ros.conversions import report_msg_to_dict, report_to_msg
    rep = PlanReport(planner_requested='llm_local', planner_used='astar', fallback_used=True,
                     decoding='none', raw_valid=False, repaired=True, candidates=4, chosen=-1,
                     model_id='m', model_sha256='ab' * 32, planning_time=0.25,
                     error=ErrorCode.NONE, raw_length=3.5, path_length=12.0)
    d = report_msg_to_dict(report_to_msg(rep, 'replan', 'map'))
    assert json.loads(json.dumps(d)) == d
    assert d['trigger'] == 'replan' and d['frame_id'] == 'map' and d['stamp'] == 0.0
    for k in ('planner_requested', 'planner_used', 'fallback_used', 'decoding', 'raw_valid',
              'repaired', 'shortcut_applied', 'candidates', 'chosen', 'model_id',
              'model_sha256', 'planning_time', 'raw_length', 'path_length'):
        assert d[k] == getattr(rep, k), k
    assert d['error_code'] == 0 and d['error_msg'] == ''


def test_stamps_in_ns_exact_and_in_s():
    """One stamp conversion for every node: ns exact both ways (the lockstep hand-overs
    compare stamps for equality; a float round trip would not be), seconds for
    arithmetic."""
    from builtin_interfaces.msg import Time
    for ns in (0, 1, 999_999_999, 1_000_000_000, 1_766_650_000_123_456_789):
        t = time_from_ns(ns)
        assert isinstance(t, Time)
        assert 0 <= t.nanosec < 1_000_000_000
        assert stamp_ns(t) == ns
        assert stamp_s(t) == pytest.approx(ns * 1e-9, abs=1e-9 * max(1.0, ns * 1e-9))
    assert stamp_s(Time(sec=2, nanosec=500_000_000)) == 2.5
