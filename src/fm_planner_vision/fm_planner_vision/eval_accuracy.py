"""Accuracy of the detector on synthetic-camera frames over the paper scenarios and T1-T3.

For each scenario, seeded random camera poses in free space (at the scenario's flight
altitude, looking roughly at one of its obstacles) are rendered with the synthetic
RGB-D camera, with and without sensor imperfections, and run through the ``depth``
backend frame by frame (single-frame accuracy: no tracker). Detections are matched to
the ground-truth boxes in view:

* expected: a box entirely inside the image (all corners) with >= 200 visible pixels
  (not hidden); missing one is a *miss*;
* partial: visible but cut by the image border or partly hidden; matching one is fine,
  missing it is not a miss (its centre cannot be measured from the frame);
* a detection that matches no visible box is a *false positive*; one more than 1 m
  from every obstacle of the scenario comes from floor or walls (*structure FP*).

Errors are centre distances, horizontal (what the 2D planner uses) and 3D, binned by
the range from the camera to the box surface.

Usage: ``python -m fm_planner_vision.eval_accuracy [--poses 40] [--out docs/benchmarks/vision.md]``
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from fm_planner_core.frames import quat_from_yaw
from fm_planner_core.geometry import CollisionChecker, point_box_distance
from fm_planner_core.scenarios import PAPER_SCENARIOS, PHYSICAL_TASKS, load_scenario

from .depth_detector import (DepthConfig, DepthDetector, EmptyDepthError, FrameGeometry,
                             detect_boxes)
from .projection import CameraModel, Mount, camera_in_map

RANGE_BINS = ((0.0, 1.0), (1.0, 2.0), (2.0, 3.0), (3.0, 4.0), (4.0, 5.0), (5.0, 6.0),
              (6.0, 99.0))
MIN_EXPECTED_PX = 200


@dataclass
class Tally:
    """Results of one evaluation run (one noise setting)."""

    errors_xy: list[tuple[float, float]] = field(default_factory=list)  # (range, err)
    errors_3d: list[tuple[float, float]] = field(default_factory=list)
    partial_xy: list[float] = field(default_factory=list)
    frames: int = 0
    expected: int = 0
    misses: int = 0
    fp: int = 0
    fp_structure: int = 0
    empty_frames: int = 0
    seconds: float = 0.0
    per_scenario: dict = field(default_factory=dict)
    structure_fp: list = field(default_factory=list)  # (scenario, pose, yaw, box)


def projected_area(box, frame, intr) -> float:
    """Image area [px] the box would cover if nothing hid it (convex hull of corners)."""
    import cv2
    lo, hi = box.lo, box.hi
    c = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                  for z in (lo[2], hi[2])])
    pc = (c - frame.camera_position) @ frame.camera_rotation
    if np.any(pc[:, 2] <= 1e-3):
        return math.inf
    uv = np.stack([intr.fx * pc[:, 0] / pc[:, 2] + intr.cx,
                   intr.fy * pc[:, 1] / pc[:, 2] + intr.cy], axis=1).astype(np.float32)
    return float(cv2.contourArea(cv2.convexHull(uv)))


def sample_poses(scenario, n: int, rng: np.random.Generator):
    """Free-space camera poses looking roughly at the scenario's obstacles."""
    b = scenario.bounds
    chk = CollisionChecker(scenario.obstacles, b, clearance=0.4)
    z = scenario.start[2]
    poses = []
    tries = 0
    while len(poses) < n and tries < 100 * n:
        tries += 1
        p = (rng.uniform(b.xmin + 0.3, b.xmax - 0.3), rng.uniform(b.ymin + 0.3, b.ymax - 0.3), z)
        if not chk.point_free(p):
            continue
        target = scenario.obstacles[int(rng.integers(len(scenario.obstacles)))].center
        d = math.dist(p[:2], target[:2])
        if not 0.8 < d < 8.0:
            continue
        yaw = math.atan2(target[1] - p[1], target[0] - p[0]) + rng.uniform(-0.4, 0.4)
        poses.append((p, yaw))
    return poses


def evaluate(names, n_poses: int = 40, noise: bool = True, seed: int = 0,
             config: DepthConfig | None = None, progress: bool = False,
             roi_from_bounds: bool = False) -> Tally:
    """Run the evaluation over scenarios ``names``; see the module docstring.

    ``roi_from_bounds`` crops each scenario's points to its bounds (the flight arena;
    the simulated walls stand 1 m outside it).
    """
    from fm_planner_sim.camera import Imperfections, Intrinsics, RGBDCamera, room_from_bounds
    from fm_planner_sim.camera import Mount as SimMount
    cfg = base_cfg = config or DepthConfig()
    det = DepthDetector(cfg)
    intr = Intrinsics()
    model = CameraModel(intr.width, intr.height, intr.fx, intr.fy, intr.cx, intr.cy)
    mount = Mount()
    tally = Tally()
    jobs = []
    for si, name in enumerate(names):
        sc = load_scenario(name)
        rng = np.random.default_rng(seed + 1000 * si)
        jobs += [(sc, p, yaw) for p, yaw in sample_poses(sc, n_poses, rng)]
    it = jobs
    if progress:
        from tqdm import tqdm
        it = tqdm(jobs, desc=f"frames ({'noise' if noise else 'clean'})", file=sys.stderr)
    cams = {}
    for sc, p, yaw in it:
        if sc.name not in cams:
            imp = Imperfections.realsense() if noise else Imperfections()
            cams[sc.name] = RGBDCamera(sc.obstacles, room_from_bounds(sc.bounds), intr,
                                       SimMount(mount.xyz, mount.rpy), imp, seed=seed)
        cam = cams[sc.name]
        if roi_from_bounds:
            cfg = replace(base_cfg, roi=sc.bounds)
            det = DepthDetector(cfg)
        q = quat_from_yaw(yaw)
        f = cam.render(p, q)
        t0 = time.perf_counter()
        origin, rot = camera_in_map(p, q, mount)
        try:
            est = detect_boxes(det, FrameGeometry(f.depth, model, origin, rot, cfg))
        except EmptyDepthError:
            est = []
            tally.empty_frames += 1
        tally.seconds += time.perf_counter() - t0
        tally.frames += 1
        st = tally.per_scenario.setdefault(sc.name, {'frames': 0, 'expected': 0, 'misses': 0,
                                                     'fp': 0})
        st['frames'] += 1
        visible = []
        for i, b in enumerate(sc.obstacles):
            if f.visible.get(b.id or str(i), 0) == 0:
                continue
            px = int(np.count_nonzero((f.surface == i) & (f.depth <= cfg.max_range)))
            full = (px >= MIN_EXPECTED_PX
                    and cam.box_fully_in_view(b, f.camera_position, f.camera_rotation)
                    and px >= 0.8 * projected_area(b, f, intr))
            visible.append((b, full))
        # greedy matching by horizontal centre distance
        pairs = sorted((math.dist(e.box.center[:2], b.center[:2]), ei, bi)
                       for ei, e in enumerate(est) for bi, (b, _) in enumerate(visible))
        used_e, used_b = set(), set()
        for dist, ei, bi in pairs:
            b, full = visible[bi]
            if ei in used_e or bi in used_b or dist > max(0.5, max(b.size[:2])):
                continue
            used_e.add(ei)
            used_b.add(bi)
            e = est[ei]
            rng_m = point_box_distance(f.camera_position, b)
            if full:
                tally.errors_xy.append((rng_m, dist))
                tally.errors_3d.append((rng_m, math.dist(e.box.center, b.center)))
            else:
                tally.partial_xy.append(dist)
        for bi, (b, full) in enumerate(visible):
            if full:
                tally.expected += 1
                st['expected'] += 1
                if bi not in used_b:
                    tally.misses += 1
                    st['misses'] += 1
        for ei, e in enumerate(est):
            if ei in used_e:
                continue
            tally.fp += 1
            st['fp'] += 1
            if min(point_box_distance(e.box.center, b) for b in sc.obstacles) > 1.0:
                tally.fp_structure += 1
                tally.structure_fp.append((sc.name, p, yaw, e.box))
    return tally


@dataclass
class FlightResult:
    """Tracker state at the end of one simulated flight along a planned path."""

    scenario: str
    frames: int
    seen: int  # obstacles fully in view (unoccluded) in at least one frame
    confirmed_true: int  # seen obstacles that ended as a confirmed track
    false_tracks: int  # confirmed tracks matching no obstacle
    errors_xy: list[float] = field(default_factory=list)
    id_changes: int = 0  # times the track id matched to one obstacle changed


def fly(name: str, noise: bool = True, step: float = 0.15, seed: int = 0,
        planner: str = 'visibility') -> FlightResult:
    """Fly the scenario's planned path (heading along the path), detector + tracker on
    every frame; compare the confirmed tracks with the scenario at the end."""
    from fm_planner_core.geometry import interpolate
    from fm_planner_core.planning import create_planner, run_planner
    from fm_planner_sim.camera import Imperfections, Intrinsics, RGBDCamera, room_from_bounds
    from .pipeline import Pipeline
    sc = load_scenario(name)
    res = run_planner(create_planner(planner), sc.problem(), 30.0)
    if not res.ok:
        raise RuntimeError(f'{planner} found no path for {name}: {res.message}')
    path = np.asarray(interpolate(res.path, step))
    intr = Intrinsics()
    model = CameraModel(intr.width, intr.height, intr.fx, intr.fy, intr.cx, intr.cy)
    cam = RGBDCamera(sc.obstacles, room_from_bounds(sc.bounds), intr,
                     imperfections=Imperfections.realsense() if noise else None, seed=seed)
    pipe = Pipeline(DepthDetector())
    seen = set()
    ids: dict[str, str] = {}
    changes = 0
    look = max(1, int(round(1.0 / step)))  # heading towards the point 1 m ahead
    for i, p in enumerate(path):
        a = path[min(i + look, len(path) - 1)]
        if np.linalg.norm(a[:2] - p[:2]) < 1e-6:
            a = path[-1] + (path[-1] - path[max(0, len(path) - 1 - look)])
        q = quat_from_yaw(math.atan2(a[1] - p[1], a[0] - p[0]))
        f = cam.render(p, q)
        out = pipe.process(f.depth, model, p, q, f.color, stamp=i * step).obstacles
        for j, b in enumerate(sc.obstacles):
            px = int(np.count_nonzero((f.surface == j) & (f.depth <= pipe.depth_config.max_range)))
            if (px >= MIN_EXPECTED_PX and cam.box_fully_in_view(b, f.camera_position,
                                                                  f.camera_rotation)
                    and px >= 0.8 * projected_area(b, f, intr)):
                seen.add(b.id)
            for t in out:
                if math.dist(t.center[:2], b.center[:2]) < 0.5:
                    if b.id in ids and ids[b.id] != t.id:
                        changes += 1
                    ids[b.id] = t.id
    final = pipe.tracker.confirmed()
    errs, true_ids = [], set()
    for b in sc.obstacles:
        d = [(math.dist(t.center[:2], b.center[:2]), t.id) for t in final]
        if d and min(d)[0] < 0.5:
            errs.append(min(d)[0])
            true_ids.add(min(d)[1])
            if b.id not in seen:
                seen.add(b.id)  # tracked from partial views: it was seen
    false = sum(1 for t in final if t.id not in true_ids)
    return FlightResult(name, len(path), len(seen), len(errs), false, errs, changes)


def _stats(vals):
    if not vals:
        return '–', '–'
    a = np.asarray(vals)
    return f'{np.median(a):.3f}', f'{np.quantile(a, 0.95):.3f}'


def binned(tally: Tally, max_range: float = 5.0) -> tuple[float, int]:
    """Median horizontal error of expected boxes at range <= max_range, and their count."""
    v = [e for r, e in tally.errors_xy if r <= max_range]
    return (float(np.median(v)) if v else math.nan), len(v)


def markdown(results: dict[str, Tally], n_poses: int, seed: int,
             flights: list[FlightResult] | None = None) -> str:
    lines = ['# Vision encoder accuracy (synthetic RGB-D camera)', '',
             'Generated by `python -m fm_planner_vision.eval_accuracy '
             f'--poses {n_poses} --seed {seed}`; backend `depth`, default parameters, '
             'single frames (no tracker). Scenarios: '
             f"{', '.join(PAPER_SCENARIOS + PHYSICAL_TASKS)}; {n_poses} seeded random free-space "
             'poses each at the flight altitude, looking at an obstacle ±23°. Camera: '
             '640×480, fx = fy = 615 px, level, 0.1 m ahead of base_link. "noise" = '
             '`Imperfections.realsense()`: σ = 0.002 + 0.005·z² m, edge holes (2 px, 60 %), '
             '1 % dropouts, colour noise, exposure jitter.', '',
             'Error = distance between estimated and true box centre; **xy** is the '
             'horizontal error (what the planner uses), 3D includes height (the top of a '
             'box close to the camera can be above the field of view). Range = camera to '
             'box surface. Only boxes fully inside the image and unoccluded count as '
             'expected (misses); partially visible ones may match but are not scored.', '',
             '| depth | range [m] | n | xy median [m] | xy p95 [m] | 3D median [m] | 3D p95 [m] |',
             '|---|---|---|---|---|---|---|']
    for key, t in results.items():
        for lo, hi in RANGE_BINS:
            xy = [e for r, e in t.errors_xy if lo <= r < hi]
            e3 = [e for r, e in t.errors_3d if lo <= r < hi]
            if not xy:
                continue
            label = f'{lo:.0f}–{hi:.0f}' if hi < 90 else f'≥ {lo:.0f}'
            lines.append(f'| {key} | {label} | {len(xy)} | {_stats(xy)[0]} | {_stats(xy)[1]} '
                         f'| {_stats(e3)[0]} | {_stats(e3)[1]} |')
    lines += ['', '| depth | frames | expected boxes | misses / frame | false pos. / frame '
              '| FP from floor/walls | partial boxes: xy median [m] | detector ms / frame |',
              '|---|---|---|---|---|---|---|---|']
    for key, t in results.items():
        lines.append(f'| {key} | {t.frames} | {t.expected} | {t.misses / max(t.frames, 1):.3f} '
                     f'| {t.fp / max(t.frames, 1):.3f} | {t.fp_structure} | '
                     f'{_stats(t.partial_xy)[0]} | {1000 * t.seconds / max(t.frames, 1):.1f} |')
    lines += ['', '| depth | scenario | frames | expected | misses | false pos. |',
              '|---|---|---|---|---|---|']
    for key, t in results.items():
        for name, st in t.per_scenario.items():
            lines.append(f"| {key} | {name} | {st['frames']} | {st['expected']} | "
                         f"{st['misses']} | {st['fp']} |")
    if flights:
        lines += ['', '## Flights (detector + tracker)', '',
                  'Each scenario flown along its `visibility` planner path (0.15 m between '
                  'frames, heading towards the path 1 m ahead), noise on, default tracker '
                  '(k = 3, m = 5, gate 0.6 m). At the end of the flight: obstacles seen '
                  'whole at least once, how many of them are confirmed tracks, their '
                  'horizontal error, confirmed tracks that match no obstacle, and id '
                  'changes of a matched obstacle during the flight.', '',
                  '| scenario | frames | obstacles (seen) | confirmed | false tracks | '
                  'xy error median [m] | xy error max [m] | id changes |',
                  '|---|---|---|---|---|---|---|---|']
        for fr in flights:
            n_obst = len(load_scenario(fr.scenario).obstacles)
            e = fr.errors_xy
            lines.append(f'| {fr.scenario} | {fr.frames} | {n_obst} ({fr.seen}) | '
                         f'{fr.confirmed_true} | {fr.false_tracks} | '
                         f"{(f'{np.median(e):.3f}' if e else '–')} | "
                         f"{(f'{max(e):.3f}' if e else '–')} | {fr.id_changes} |")
    lines += ['', '## Targets', '']
    for key, t in results.items():
        med, n = binned(t)
        ok = med <= 0.10 and t.fp_structure == 0
        lines.append(f'- {key}: median xy error at ≤ 5 m = {med:.3f} m over {n} boxes '
                     f'(target ≤ 0.10 m); false obstacles from floor/walls: {t.fp_structure} '
                     f"(target 0) — {'met' if ok else 'NOT met'}")
    return '\n'.join(lines) + '\n'


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--poses', type=int, default=40, help='poses per scenario')
    ap.add_argument('--seed', type=int, default=0)
    ap.add_argument('--out', default='docs/benchmarks/vision.md')
    ap.add_argument('--scenarios', nargs='*', default=list(PAPER_SCENARIOS + PHYSICAL_TASKS))
    a = ap.parse_args(argv)
    results = {}
    for noise in (False, True):
        results['noise' if noise else 'clean'] = evaluate(a.scenarios, a.poses, noise,
                                                          a.seed, progress=True)
    # The same frames with the arena crop (roi = the scenario bounds) as a user sets it.
    results['noise + roi'] = evaluate(a.scenarios, a.poses, True, a.seed, progress=True,
                                      roi_from_bounds=True)
    flights = [fly(n, True, seed=a.seed) for n in a.scenarios]
    text = markdown(results, a.poses, a.seed, flights)
    out = Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text, encoding='utf-8')
    print(text)
    return 0


if __name__ == '__main__':
    sys.exit(main())
