"""Accuracy targets on a small set of synthetic-camera frames (the full evaluation is
``python -m fm_planner_vision.eval_accuracy``, written to docs/benchmarks/vision.md)."""

import math

import numpy as np
import pytest

pytest.importorskip('fm_planner_sim.camera')

from fm_planner_core.frames import quat_from_yaw  # noqa: E402
from fm_planner_core.geometry import Bounds, Box  # noqa: E402
from fm_planner_sim.camera import Imperfections, RGBDCamera  # noqa: E402
from fm_planner_vision.depth_detector import (DepthConfig, DepthDetector,  # noqa: E402
                                              FrameGeometry, detect_boxes)
from fm_planner_vision.eval_accuracy import binned, evaluate, main, provenance  # noqa: E402
from fm_planner_vision.pipeline import Pipeline  # noqa: E402
from fm_planner_vision.projection import CameraModel, Mount, camera_in_map  # noqa: E402

MODEL = CameraModel(640, 480, 615.0, 615.0, 320.0, 240.0)


@pytest.mark.parametrize('noise', [False, True])
def test_targets_on_paper_and_physical_scenarios(noise):
    t = evaluate(['s2', 'obs5', 't1', 't3'], n_poses=5, noise=noise, seed=11)
    med, n = binned(t, 5.0)
    assert n >= 8
    assert med <= 0.10, f'median horizontal error {med:.3f} m at <= 5 m'
    assert t.fp_structure == 0, 'false obstacle from floor or walls'
    assert t.misses <= 0.2 * t.expected


def test_floor_and_walls_alone_give_no_obstacle():
    room = Bounds(-3, 3, -2, 6, 0, 3)
    cam = RGBDCamera([], room, imperfections=Imperfections.realsense(), seed=1)
    det = DepthDetector()
    for pos, yaw in [((0, 0, 0.5), math.pi / 2), ((2.5, 5.0, 0.5), math.pi / 4),
                     ((-2.5, -1.5, 1.5), -2.5), ((0, 4, 0.3), 0.0)]:
        q = quat_from_yaw(yaw)
        f = cam.render(pos, q)
        o, r = camera_in_map(pos, q, Mount())
        assert detect_boxes(det, FrameGeometry(f.depth, MODEL, o, r, DepthConfig())) == []


def test_bad_frames_invent_nothing_and_cost_no_track():
    box = Box((0.0, 3.6, 0.5), (1.0, 1.0, 1.0), id='b')
    room = Bounds(-3, 3, -2, 7, 0, 3)
    cam = RGBDCamera([box], room)
    q = quat_from_yaw(math.pi / 2)
    f = cam.render((0, 0, 0.5), q)
    pipe = Pipeline(DepthDetector())
    from fm_planner_vision.tracking import TrackerConfig
    pipe.tracker.config = TrackerConfig(confirm_frames=2, max_misses=1)
    for _ in range(2):
        res = pipe.process(f.depth, MODEL, (0, 0, 0.5), q)
    assert len(res.obstacles) == 1 and not res.warning
    assert np.allclose(res.obstacles[0].center, box.center, atol=0.05)
    empty = np.full((480, 640), np.nan, np.float32)
    res = pipe.process(empty, MODEL, (0, 0, 0.5), q)
    assert 'valid' in res.warning and res.estimates == []
    assert len(res.obstacles) == 1  # the known cube survives a blank frame
    from fm_planner_vision.projection import FrameError
    with pytest.raises(FrameError):
        pipe.process(f.depth[:240], MODEL, (0, 0, 0.5), q)
    # sky where the cube was: no data, can't tell: kept
    g = RGBDCamera([], None).render((0, 0, 0.5), q)
    assert len(pipe.process(g.depth, MODEL, (0, 0, 0.5), q).obstacles) == 1
    # the cube is removed from the room (the wall behind shows): one expected miss
    # drops it (m = 1)
    g = RGBDCamera([], room).render((0, 0, 0.5), q)
    assert pipe.process(g.depth, MODEL, (0, 0, 0.5), q).obstacles == []


@pytest.mark.parametrize('rpy', [(0.0, 0.17, 0.0), (0.05, -0.1, 0.08)])
def test_mount_transform_agrees_between_camera_and_detector(rpy):
    """Pitched/rolled/yawed mount (independently implemented in sim and vision)."""
    from fm_planner_sim.camera import Mount as SimMount
    box = Box((0.2, 4.5, 0.5), (1.0, 1.0, 1.0), id='b')
    xyz = (0.12, -0.03, 0.05)
    cam = RGBDCamera([box], Bounds(-3, 3, -2, 8, 0, 3), mount=SimMount(xyz, rpy),
                     imperfections=Imperfections.realsense(), seed=4)
    pos, q = (0.3, 0.2, 0.7), quat_from_yaw(math.radians(92))
    f = cam.render(pos, q)
    assert cam.box_fully_in_view(box, f.camera_position, f.camera_rotation)
    o, r = camera_in_map(pos, q, Mount(xyz, rpy))
    assert np.allclose(o, f.camera_position) and np.allclose(r, f.camera_rotation)
    est = detect_boxes(DepthDetector(), FrameGeometry(f.depth, MODEL, o, r, DepthConfig()))
    assert len(est) == 1
    assert math.dist(est[0].box.center[:2], box.center[:2]) < 0.06


def test_box_cut_by_the_side_border_is_reported_when_an_roi_crops_the_walls():
    """T3's obstacle o4 seen close beside the vehicle fills the right part of the image,
    cut by the border (the flight that grazed it never saw it whole). Without an ROI
    such regions are dropped (wall patches look alike); with the arena as ROI it is
    reported as a partial box that covers the part seen."""
    from fm_planner_core.scenarios import load_scenario
    from fm_planner_sim.camera import room_from_bounds
    sc = load_scenario('t3')
    o4 = next(o for o in sc.obstacles if o.id == 'o4')
    cam = RGBDCamera(sc.obstacles, room_from_bounds(sc.bounds),
                     imperfections=Imperfections.realsense(), seed=2)
    det = DepthDetector()
    pos, q = (-1.15, 4.43, 0.6), quat_from_yaw(math.radians(45))
    f = cam.render(pos, q)
    o, r = camera_in_map(pos, q, Mount())
    b = sc.bounds
    roi = Bounds(b.xmin - 0.5, b.xmax + 0.5, b.ymin - 0.5, b.ymax + 0.5, b.zmin, b.zmax)
    no_roi = detect_boxes(det, FrameGeometry(f.depth, MODEL, o, r, DepthConfig()))
    assert not any(abs(e.box.center[0] - o4.center[0]) < 0.5
                   and abs(e.box.center[1] - o4.center[1]) < 0.5 for e in no_roi)
    cfg = DepthConfig(roi=roi)
    est = detect_boxes(DepthDetector(cfg), FrameGeometry(f.depth, MODEL, o, r, cfg))
    near = [e for e in est if abs(e.box.center[0] - o4.center[0]) < 0.5
            and abs(e.box.center[1] - o4.center[1]) < 0.5]
    assert len(near) == 1 and near[0].side_cut and near[0].truncated
    # the partial box lies within the true one (+ a few cm of noise) and covers the
    # face towards the vehicle
    lo, hi = np.asarray(near[0].box.lo), np.asarray(near[0].box.hi)
    assert np.all(lo[:2] >= np.asarray(o4.lo[:2]) - 0.06)
    assert np.all(hi[:2] <= np.asarray(o4.hi[:2]) + 0.06)
    assert lo[0] == pytest.approx(o4.lo[0], abs=0.06)  # the west face, seen
    # and nothing else appears (the walls are cropped)
    assert len(est) == len([e for e in est if any(
        abs(e.box.center[0] - ob.center[0]) < 0.6 and abs(e.box.center[1] - ob.center[1]) < 0.6
        for ob in sc.obstacles)])


def _head_commit() -> str:
    """HEAD of the checkout holding fm_planner_vision ('unknown' outside git)."""
    import subprocess
    from pathlib import Path
    import fm_planner_vision
    r = subprocess.run(['git', '-C', str(Path(fm_planner_vision.__file__).resolve().parent),
                        'rev-parse', 'HEAD'], capture_output=True, text=True)
    return r.stdout.strip() if r.returncode == 0 else 'unknown'


def _check_header(line: str, command: str):
    import datetime
    import re
    m = re.fullmatch(r'Generated by `(.+)` at commit `([^`]+)` on (\d{4}-\d\d-\d\d \d\d:\d\d) UTC '
                     r'\(load average [\d.]+, [\d.]+, [\d.]+ on \d+ CPU threads .*\)\.', line)
    assert m, line
    assert m.group(1) == command
    assert m.group(2).split('-dirty.')[0] == _head_commit()
    made = datetime.datetime.strptime(m.group(3), '%Y-%m-%d %H:%M').replace(
        tzinfo=datetime.timezone.utc)
    age = datetime.datetime.now(datetime.timezone.utc) - made
    assert datetime.timedelta(0) <= age < datetime.timedelta(minutes=30)


def test_page_is_headed_by_commit_command_and_date(tmp_path):
    """The page eval_accuracy writes says which commit made it, with which exact command
    line, when and under which load (one pose, one short scenario)."""
    out = tmp_path / 'vision.md'
    argv = ['--poses', '1', '--scenarios', 't1', '--out', str(out)]
    assert main(argv) == 0
    lines = out.read_text(encoding='utf-8').splitlines()
    assert lines[0] == '# Vision encoder accuracy (synthetic RGB-D camera)'
    _check_header(lines[2], 'python -m fm_planner_vision.eval_accuracy ' + ' '.join(argv))
    assert 'Scenarios: t1;' in out.read_text(encoding='utf-8')


def test_fps_page_is_headed_by_the_same_provenance(tmp_path):
    """bench_detector's page carries the same header (its timing run is too slow for a
    unit test: the page is built from given timings)."""
    from fm_planner_vision.bench_detector import markdown
    argv = ['--frames', '3', '--out', str(tmp_path / 'fps.md')]
    text = markdown([('depth', '–', 0.01, 0.02)], [('s2, clean', 0.02)],
                    provenance('fm_planner_vision.bench_detector', argv, tmp_path / 'fps.md'))
    lines = text.splitlines()
    _check_header(lines[2], 'python -m fm_planner_vision.bench_detector ' + ' '.join(argv))
    assert '| depth | – | 10.0 | 20.0 | 100.0 |' in lines
    assert '| s2, clean | 20.0 | 50.0 |' in lines
