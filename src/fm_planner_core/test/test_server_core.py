"""PlannerCore (the planner server without ROS): worker, latest-wins, deadlines, races."""

import threading
import time

import pytest

from fm_planner_core.geometry import Box, CollisionChecker
from fm_planner_core.planning import (ErrorCode, Planner, PlanResult, PlanningProblem,
                                      create_planner, run_planner)
from fm_planner_core.params import defaults
from fm_planner_core.server import (SERVER_PARAMS, BackendCache, PlannerCore, ServerConfig,
                                    backend_schemas)


def config(**kw):
    v = defaults(SERVER_PARAMS)
    v.update(default_planner='visibility', replan_min_interval=0.0)
    v.update(kw)
    return ServerConfig.from_values(v)


class Published:
    def __init__(self):
        self.items = []
        self.cond = threading.Condition()

    def __call__(self, res, why):
        with self.cond:
            self.items.append((res, why))
            self.cond.notify_all()

    def wait(self, n, timeout=20.0):
        with self.cond:
            return self.cond.wait_for(lambda: len(self.items) >= n, timeout)


def first_path(core, pub, obstacles=()):
    """The usual start: vehicle at S1's start, ``obstacles``, the goal; waits for a path."""
    core.on_pose((0.0, -6.0, 0.5))
    core.on_obstacles(list(obstacles))
    core.on_goal((0.0, 6.0, 0.5))
    assert pub.wait(1)


def core_with(cfg, delays=None):
    delays = delays or {}
    cache = BackendCache(lambda pid: {'delay': delays.get(pid, 0.0)})
    pub = Published()
    logs = []
    core = PlannerCore(cfg, cache, pub, lambda lvl, text: logs.append((lvl, text)))
    core.start()
    return core, pub, logs


def test_config_rejects_unknown_planner_and_bad_bounds():
    with pytest.raises(ValueError, match='unknown'):
        config(planners=['astar', 'nope'])
    with pytest.raises(ValueError, match='bounds.x'):
        config(**{'bounds.x': [3.0, -3.0]})
    with pytest.raises(ValueError, match='default_planner'):
        config(default_planner='rrt', planners=['astar'])


def test_every_constructor_keyword_is_in_the_schema():
    """A backend cannot take a parameter its schema does not declare (and vice versa)."""
    import inspect
    from fm_planner_core.planning import available_planners, planner_class
    for pid, schema in backend_schemas(available_planners()).items():
        names = {p.name for p in schema} - {'delay'}
        sig = inspect.signature(planner_class(pid).__init__)
        kwargs = {n for n, p in sig.parameters.items()
                  if n != 'self' and p.kind == p.POSITIONAL_OR_KEYWORD}
        if not kwargs:      # a **params constructor checks them against its schema itself
            continue
        assert names <= kwargs, (pid, names - kwargs)
        assert kwargs - {'remove_loops'} <= names, (pid, kwargs - names)
        # One default per parameter: the constructor's (for a direct create_planner)
        # equals the schema's (the node's); llm_local's threads once differed (0 vs 1).
        for spec in schema:
            if spec.name in sig.parameters:
                d = sig.parameters[spec.name].default
                assert d is inspect.Parameter.empty or d == spec.default, \
                    (pid, spec.name, d, spec.default)


def test_goal_plans_and_obstacles_do_not_wait_behind_a_slow_plan():
    core, pub, _ = core_with(config(), delays={'visibility': 1.0})
    try:
        core.on_pose((0.0, -6.0, 0.5))
        core.on_goal((0.0, 6.0, 0.5))
        time.sleep(0.1)
        t0 = time.monotonic()
        for k in range(200):   # obstacle callbacks return at once while the worker plans
            core.on_obstacles([Box((2.5, 0.0, 0.5), (0.2, 0.2, 1.0), id=f'o{k}')])
        assert time.monotonic() - t0 < 0.5
        assert pub.wait(1)
        res, why = pub.items[0]
        assert res is not None and res.ok and why == 'goal_pose'
    finally:
        core.stop()


def test_newer_goal_replaces_a_pending_one():
    core, pub, logs = core_with(config(), delays={'visibility': 0.5})
    try:
        core.on_pose((0.0, -6.0, 0.5))
        core.on_goal((0.0, 6.0, 0.5))
        time.sleep(0.1)                     # the worker is planning goal 1
        core.on_goal((1.0, 6.0, 0.5))       # pending ...
        core.on_goal((2.0, 6.0, 0.5))       # ... replaced: never planned
        assert pub.wait(1)
        time.sleep(0.8)
        # Goal 1 was superseded while it was planned (not published), the pending goal
        # was replaced, and only the newest one was planned and published.
        goals = [res.path[-1] for res, _ in pub.items if res is not None]
        assert goals == [(2.0, 6.0, 0.5)]
        planned = [t for _, t in logs if t.startswith('goal_pose: planner=')]
        assert len(planned) == 2
    finally:
        core.stop()


def test_obstacles_seen_while_planning_block_publication():
    core, pub, logs = core_with(config(), delays={'visibility': 0.6})
    try:
        core.on_pose((0.0, -6.0, 0.5))
        core.on_obstacles([])
        core.on_goal((0.0, 6.0, 0.5))
        time.sleep(0.2)
        # Seen while the (straight) path is being planned: it must never be published.
        wall = [Box((0.0, 0.0, 0.5), (2.0, 1.0, 1.0), id='late')]
        core.on_obstacles(wall)
        assert pub.wait(1)
        res, _ = pub.items[0]
        assert res is not None and res.ok
        from fm_planner_core.geometry import CollisionChecker
        assert CollisionChecker(wall, None, 0.7).path_free(res.path)
        assert any('seen while it was planned' in t for _, t in logs)
    finally:
        core.stop()


def test_failed_replan_publishes_hold_and_flight_end_stops_replanning():
    core, pub, logs = core_with(config(escape_distance=0.0, min_replan_clearance=5.0))
    try:
        first_path(core, pub)
        core.on_executor_state('FOLLOWING')
        # A box swallowing the vehicle: no escape, no reduced plan -> hold (None).
        core.on_obstacles([Box((0.0, -6.0, 0.5), (1.0, 1.0, 1.0), id='on_top')])
        assert pub.wait(2)
        assert pub.items[1][0] is None
        core.on_executor_state('LANDED')
        deadline = time.monotonic() + 5.0
        while core.policy.goal is not None and time.monotonic() < deadline:
            time.sleep(0.02)
        assert core.policy.goal is None
        n = len(pub.items)
        core.on_obstacles([])
        time.sleep(0.3)
        assert len(pub.items) == n        # nothing replanned for an ended flight
    finally:
        core.stop()


def test_a_safety_hold_the_planner_does_not_see_makes_it_replan():
    """The executor rejects or stops for a path the planner still believes clear (its check
    ran on obstacles a moment older, or on the join from where the vehicle is now): the
    hold alone makes the planner replan, once per replan_on_hold_after, not never."""
    core, pub, logs = core_with(config(replan_on_hold_after=0.3))
    try:
        first_path(core, pub)
        core.on_executor_state('FOLLOWING')
        core.on_executor_state('HOLDING', 'path rejected: UNSAFE: unsafe against the latest '
                                          'obstacles')
        assert pub.wait(2, timeout=10.0)
        res, why = pub.items[1]
        assert res is not None and res.ok and why == 'replan'
        assert any('the executor holds (path rejected' in t for _, t in logs)
        # Still holding for the same reason: one more replan per period, not a storm.
        assert pub.wait(3, timeout=10.0)
        t3 = time.monotonic()
        core.on_executor_state('FOLLOWING')
        n = len(pub.items)
        assert not pub.wait(n + 1, timeout=1.0)
        assert time.monotonic() - t3 >= 0.9
    finally:
        core.stop()


def test_a_hold_is_not_a_replan_trigger_when_disabled_or_brief():
    core, pub, _ = core_with(config(replan_on_hold_after=0.0))
    try:
        first_path(core, pub)
        core.on_executor_state('HOLDING', 'safety stop: the path passes 0.30 m from o1')
        assert not pub.wait(2, timeout=1.5)
    finally:
        core.stop()
    core, pub, _ = core_with(config(replan_on_hold_after=1.0))
    try:
        first_path(core, pub)
        # A hold shorter than replan_on_hold_after (the executor accepted a path again),
        # and a hold without a safety reason (goal reached, land disabled): no replan.
        core.on_executor_state('HOLDING', 'safety stop: the path passes 0.30 m from o1')
        core.on_executor_state('FOLLOWING')
        core.on_executor_state('HOLDING', '')
        assert not pub.wait(2, timeout=2.0)
    finally:
        core.stop()


def test_service_requests_are_answered_in_order():
    core, _, _ = core_with(config())
    try:
        futs = [core.request((0.0, -6.0, 0.5), (0.0, float(y), 0.5), [], '')
                for y in range(1, 6)]
        results = [f.result(timeout=20) for f in futs]
        assert all(r.ok for r in results)
        assert [r.path[-1][1] for r in results] == [1.0, 2.0, 3.0, 4.0, 5.0]
        bad = core.request((0.0, -6.0, 0.5), (0.0, 6.0, 0.5), [], 'llm_openai').result(5)
        assert bad.error == ErrorCode.UNKNOWN_PLANNER and 'not enabled' in bad.message
    finally:
        core.stop()


class Slow(Planner):
    id = 'slow'

    def __init__(self, seconds):
        super().__init__()
        self.seconds = seconds
        self.calls = 0

    def plan(self, problem, deadline):
        self.calls += 1
        time.sleep(self.seconds)        # ignores the deadline, like a blocked model call
        return PlanResult(waypoints=[problem.start, problem.goal])


def test_hard_deadline_abandons_an_overrunning_backend():
    problem = PlanningProblem((0.0, -6.0, 0.5), (0.0, 6.0, 0.5))
    slow = Slow(3.0)
    t0 = time.monotonic()
    res = run_planner(slow, problem, timeout=0.3)
    took = time.monotonic() - t0
    assert res.error == ErrorCode.TIMEOUT and 'abandoned' in res.message
    assert took < 0.3 + 0.5
    # The abandoned query still holds the backend: the next one times out too instead
    # of running concurrently with it, and the fallback still answers.
    fb = create_planner('visibility')
    res2 = run_planner(slow, problem, timeout=0.3, fallback=fb)
    assert res2.ok and res2.fallback_used and res2.info['primary_error'] == 'TIMEOUT'
    assert slow.calls == 1


def test_delay_injection_counts_against_the_deadline():
    problem = PlanningProblem((0.0, -6.0, 0.5), (0.0, 6.0, 0.5))
    p = create_planner('astar', delay=0.5)
    assert run_planner(p, problem, timeout=5.0).ok
    assert run_planner(create_planner('astar', delay=0.5), problem,
                       timeout=0.2).error == ErrorCode.TIMEOUT


def test_backend_cache_loads_once_under_many_threads():
    loads = []

    def params(pid):
        loads.append(pid)
        time.sleep(0.05)                # a slow model load widens the race window
        return {}

    cache = BackendCache(params)
    got, errors = [], []

    def worker():
        try:
            got.append(cache.get('astar'))
        except Exception as exc:  # noqa: BLE001
            errors.append(exc)

    threads = [threading.Thread(target=worker) for _ in range(32)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    assert cache.loads == 1 and loads == ['astar']
    assert all(g is got[0] for g in got)
    cache.invalidate('astar')
    assert cache.get('astar') is not got[0] and cache.loads == 2


class Repairing(Planner):
    """An LLM-like backend: its own answer collides, its refined path does not."""

    id = 'repairing'
    model_id = 'fake-model'
    model_sha256 = 'ab' * 32

    def plan(self, problem, deadline):
        raw = [problem.start, (0.0, 0.0, 0.5), problem.goal]          # through the box
        fixed = [problem.start, (2.0, 0.0, 0.5), problem.goal]
        return PlanResult(path=fixed, waypoints=raw, info={
            'repaired': True, 'decoding': 'syntax', 'samples': 4, 'chosen': 2})


def test_report_says_who_did_what():
    box = Box((0.0, 0.0, 0.5), (1.0, 1.0, 1.0), id='b')
    problem = PlanningProblem((0.0, -6.0, 0.5), (0.0, 6.0, 0.5), (box,))
    res = run_planner(Repairing(), problem, timeout=5.0)
    r = res.report
    assert res.ok and r.planner_used == 'repairing' and not r.fallback_used
    assert not r.raw_valid and r.repaired and r.decoding == 'syntax'
    assert (r.candidates, r.chosen) == (4, 2)
    assert r.model_id == 'fake-model' and r.model_sha256 == 'ab' * 32
    assert r.raw_length == pytest.approx(12.0) and r.path_length > r.raw_length
    vis = run_planner(create_planner('visibility'), problem, timeout=5.0).report
    assert vis.raw_valid and not vis.repaired and vis.decoding == 'none' and not vis.model_id
    # A failing primary: the fallback's answer is the one judged, and it says so.
    class Broken(Planner):
        id = 'broken'

        def plan(self, problem, deadline):
            raise RuntimeError('boom')
    fb = run_planner(Broken(), problem, timeout=5.0, fallback=create_planner('astar')).report
    assert fb.fallback_used and fb.planner_requested == 'broken' and fb.planner_used == 'astar'
    assert fb.raw_valid


def test_a_third_party_package_adds_a_planner_by_entry_point(tmp_path, monkeypatch):
    """No edit of this repository: an installed distribution's entry point is enough."""
    import sys
    from fm_planner_core import planning
    pkg = tmp_path / 'thirdparty_planner'
    pkg.mkdir()
    (pkg / '__init__.py').write_text(
        'from fm_planner_core.params import ParamSpec\n'
        'from fm_planner_core.planning import Planner, PlanResult\n'
        'class Straight(Planner):\n'
        "    id = 'straight'\n"
        "    param_schema = (ParamSpec('gain', 1.0, 'unused [-]', 0.0, 10.0),)\n"
        '    def __init__(self, gain=1.0):\n'
        '        super().__init__(gain=gain)\n'
        '    def plan(self, problem, deadline):\n'
        '        return PlanResult(waypoints=[problem.start, problem.goal])\n')
    dist = tmp_path / 'thirdparty_planner-1.0.dist-info'
    dist.mkdir()
    (dist / 'METADATA').write_text('Metadata-Version: 2.1\nName: thirdparty-planner\n'
                                   'Version: 1.0\n')
    (dist / 'entry_points.txt').write_text('[fm_planner.planners]\n'
                                           'straight = thirdparty_planner:Straight\n')
    monkeypatch.syspath_prepend(str(tmp_path))
    try:
        assert 'straight' in planning.planner_registry(refresh=True)
        assert [p.name for p in planning.param_schema('straight')] == ['gain', 'delay']
        problem = PlanningProblem((0.0, -6.0, 0.5), (0.0, 6.0, 0.5))
        res = run_planner(create_planner('straight', gain=2.0), problem, timeout=5.0)
        assert res.ok and res.report.planner_used == 'straight'
        cfg = config(planners=['straight', 'astar'], default_planner='straight')
        assert cfg.default_planner == 'straight'
    finally:
        sys.modules.pop('thirdparty_planner', None)
        monkeypatch.undo()
        planning.planner_registry(refresh=True)


def test_a_vehicle_on_the_ground_below_the_floor_estimate_does_not_replan():
    """PX4's ground z estimate can read below the floor: no 'leaves the bounds' replans."""
    core, pub, logs = core_with(config())
    try:
        core.on_pose((0.0, -6.0, -0.58))
        core.on_obstacles([])
        core.on_goal((0.0, 6.0, 0.5))
        assert pub.wait(1)
        for _ in range(5):
            core.on_obstacles([Box((2.5, 0.0, 0.5), (0.2, 0.2, 1.0))])
            time.sleep(0.05)
        time.sleep(0.3)
        assert len(pub.items) == 1
        assert not any('replanning' in t for _, t in logs)
    finally:
        core.stop()


def test_a_resent_goal_does_not_discard_a_slow_plan():
    """A mission resending its goal every few seconds must not livelock a slow planner:
    the plan in progress is published (without the rule, every resend discarded it)."""
    core, pub, logs = core_with(config(), delays={'visibility': 0.6})
    stop = threading.Event()

    def resend():
        while not stop.is_set():            # faster than the planner answers, until served
            core.on_goal((0.0, 6.0, 0.5))
            stop.wait(0.2)

    t = threading.Thread(target=resend, daemon=True)
    try:
        core.on_pose((0.0, -6.0, 0.5))
        core.on_obstacles([])
        t.start()
        assert pub.wait(1, timeout=5.0)
        assert pub.items[0][0] is not None and pub.items[0][0].ok
    finally:
        stop.set()
        t.join(2.0)
        core.stop()


def test_a_goal_without_a_path_ends_in_a_hold_although_it_is_resent_faster_than_planned():
    """A walled-off goal, a planner slower than the mission's resend period: the resends
    must not restart the goal each time (its retry never came, nothing was ever published
    and the mission waited for its timeout: random_30000 at 10 s latency)."""
    core, pub, logs = core_with(config(replan_min_interval=0.1), delays={'visibility': 0.5})
    stop = threading.Event()

    def resend():
        while not stop.is_set():
            core.on_goal((0.0, 6.0, 0.5))
            stop.wait(0.2)

    t = threading.Thread(target=resend, daemon=True)
    try:
        core.on_pose((0.0, -6.0, 0.5))
        core.on_obstacles([Box((0.0, 0.0, 0.5), (6.0, 1.0, 1.0), id='wall')])
        t.start()
        assert pub.wait(1, timeout=10.0)
        assert pub.items[0][0] is None        # "no safe path": an empty path
    finally:
        stop.set()
        t.join(2.0)
        core.stop()


def test_every_failed_attempt_is_reported():
    """Attribution counts every plan: a failed first plan for a goal (retried, nothing
    published) and each failed retry have their PlanReport, not only the first hold."""
    reports = []
    got = threading.Condition()

    def report(rep, trigger):
        with got:
            reports.append((rep, trigger))
            got.notify_all()
    cache = BackendCache(lambda pid: {'delay': 0.0})
    core = PlannerCore(config(replan_min_interval=0.05), cache, Published(),
                       report=report)
    core.start()
    try:
        core.on_pose((0.0, -6.0, 0.5))
        core.on_obstacles([Box((0.0, 0.0, 0.5), (6.0, 1.0, 1.0), id='wall')])
        core.on_goal((0.0, 6.0, 0.5))
        with got:
            assert got.wait_for(lambda: len(reports) >= 3, 20.0)
        assert reports[0][1] == 'goal_pose' and reports[1][1] == 'replan'
        assert all(rep.error != ErrorCode.NONE for rep, _ in reports[:3])
    finally:
        core.stop()


def test_a_failed_first_plan_is_retried():
    core, pub, logs = core_with(config(replan_min_interval=0.2))
    try:
        core.on_pose((0.0, -6.0, 0.5))
        wall = [Box((0.0, 0.0, 0.5), (6.0, 1.0, 1.0), id='wall')]   # no way through
        core.on_obstacles(wall)
        core.on_goal((0.0, 6.0, 0.5))
        deadline = time.monotonic() + 10.0
        while time.monotonic() < deadline and sum(
                t.startswith('goal_pose: planner=') for _, t in logs) < 1:
            time.sleep(0.05)
        core.on_obstacles([])                    # the wall was a detection error
        assert pub.wait(1, timeout=10.0)
        assert pub.items[0][0] is not None and pub.items[0][0].ok
    finally:
        core.stop()


def test_reset_forgets_goal_pose_and_flight_and_keeps_the_backends():
    """A benchmark's next trial in the same planner process starts as in a new one."""
    core, pub, logs = core_with(config())
    try:
        first_path(core, pub)
        core.on_executor_state('FOLLOWING')
        loads = core.backends.loads
        assert 'reset' in core.reset().result(10.0)
        # The old goal is gone: obstacles across its path make no replan (the second
        # reset is served after they were assessed: jobs run one at a time, in order).
        core.on_obstacles([Box((0.0, 0.0, 0.5), id='wall')])
        core.reset().result(10.0)
        assert len(pub.items) == 1
        # The vehicle pose and the obstacles are gone too: a goal waits for the next
        # trial's first pose and obstacle set (never planned blind: it would cross the box).
        core.on_goal((0.0, 6.0, 0.5))
        assert any('no vehicle/pose' in t for _, t in logs)
        assert any('no obstacles received since the reset' in t for _, t in logs)
        core.on_pose((0.0, -6.0, 0.5))
        # A blind plan would be published within milliseconds: none may come.
        assert not pub.wait(2, timeout=1.0)
        box = Box((0.0, 0.0, 0.5), id='box')
        core.on_obstacles([box])
        assert pub.wait(2)
        res, why = pub.items[1]
        assert why == 'goal_pose' and res.ok and res.path[0] == (0.0, -6.0, 0.5)
        assert CollisionChecker([box], None, 0.5).path_free(res.path)
        assert core.backends.loads == loads             # nothing loaded again
    finally:
        core.stop()


def test_reset_is_served_after_the_plan_in_progress_never_before_its_publication():
    core, pub, _ = core_with(config(), delays={'visibility': 0.5})
    try:
        core.on_pose((0.0, -6.0, 0.5))
        core.on_goal((0.0, 6.0, 0.5))
        with core._cond:        # the worker has taken the goal and is planning it
            assert core._cond.wait_for(lambda: core._new_goal is None, 5.0)
        core.reset().result(10.0)
        assert [why for _, why in pub.items] == ['goal_pose']     # published before
    finally:
        core.stop()


def test_the_same_obstacle_set_again_is_no_work_and_a_changed_one_is():
    """A latched map re-sent (the simulator's 1 Hz ground truth) starts no assessment:
    each would be a busy episode holding a lockstep clock; a changed set still does."""
    episodes = []
    cache = BackendCache(lambda pid: {'delay': 0.0})
    pub = Published()
    core = PlannerCore(config(), cache, pub, lambda lvl, text: None,
                       busy=lambda b: b and episodes.append(time.monotonic()))
    core.start()
    try:
        boxes = [Box((2.5, 0.0, 0.5), (1.0, 1.0, 1.0), id='a')]
        first_path(core, pub, boxes)
        deadline = time.monotonic() + 20.0
        while core._busy and time.monotonic() < deadline:
            time.sleep(0.01)
        before = len(episodes)
        for _ in range(5):
            assert not core.on_obstacles([Box((2.5, 0.0, 0.5), (1.0, 1.0, 1.0), id='a')])
        assert core._obstacles_version == 1 and not core._busy
        # A changed set is news and is assessed: busy before on_obstacles returns (a
        # lockstep clock stops at once), one more busy episode, then idle again.
        assert core.on_obstacles([Box((2.5, 0.0, 0.5), (1.0, 1.0, 1.0), id='a'),
                                  Box((-2.5, 0.0, 0.5), (1.0, 1.0, 1.0), id='b')])
        assert len(episodes) == before + 1
        assert core._obstacles_version == 2
        while core._busy and time.monotonic() < deadline:
            time.sleep(0.01)
        assert not core._busy and len(episodes) == before + 1
    finally:
        core.stop()


def test_an_obstacle_set_is_seen_at_once_when_no_news_and_after_its_assessment_when_news():
    """``obstacles_seen`` (what a lockstep simulator with the camera waits for): the same
    set again is seen at once; a new one only once the worker has assessed it (and
    replanned: its path is out first), while the core is busy from the moment it came."""
    seen, busy = [], []
    got = threading.Condition()

    def on_seen(stamp):
        with got:
            seen.append((stamp, len(pub.items)))
            got.notify_all()
    cache = BackendCache(lambda pid: {'delay': 0.0})
    pub = Published()
    core = PlannerCore(config(), cache, pub, lambda lvl, text: None,
                       busy=busy.append, obstacles_seen=on_seen)
    core.start()
    try:
        boxes = [Box((2.5, 0.0, 0.5), (1.0, 1.0, 1.0), id='a')]
        first_path(core, pub, boxes)
        with got:
            assert got.wait_for(lambda: not core._busy, 20.0)
        paths = len(pub.items)
        assert not core.on_obstacles(list(boxes), stamp='s1')    # no news: seen at once
        assert seen[-1] == ('s1', paths)
        # News that blocks the path: busy at once, seen only after the replan went out.
        wall = [Box((x, 0.0, 0.5), (0.5, 0.5, 3.0), id=f'w{i}')
                for i, x in enumerate((-0.6, 0.0, 0.6))]
        assert core.on_obstacles(boxes + wall, stamp='s2')
        assert core._busy and busy[-1] is True
        with got:
            assert got.wait_for(lambda: seen[-1][0] == 's2', 20.0), seen
        assert seen[-1][1] > paths, seen        # the replan went out before
        assert busy[-1] is False
        assert [s for s, _ in seen].count('s2') == 1
    finally:
        core.stop()


def test_a_plan_that_keeps_failing_is_retried_less_and_less_often():
    """Walled-off goal: retries 0.05, 0.1, 0.2, 0.4, 0.4 ... s apart (backoff up to
    retry_backoff_max), not every replan_min_interval: a sampling planner spends its
    whole budget on every failed try (RRT held a lockstep mission 3 min for 60 tries).
    New obstacles start the count again."""
    times = []
    got = threading.Condition()

    def report(rep, trigger):
        with got:
            times.append(time.monotonic())
            got.notify_all()
    cache = BackendCache(lambda pid: {'delay': 0.0})
    core = PlannerCore(config(replan_min_interval=0.05, retry_backoff_max=0.4), cache,
                       Published(), report=report)
    assert core.retry_wait(core.config) == 0.05
    core.start()
    wall = [Box((0.0, 0.0, 0.5), (6.0, 1.0, 1.0), id='wall')]
    try:
        core.on_pose((0.0, -6.0, 0.5))
        core.on_obstacles(wall)
        core.on_goal((0.0, 6.0, 0.5))
        with got:
            assert got.wait_for(lambda: len(times) >= 6, 20.0)
        gaps = [b - a for a, b in zip(times, times[1:])]
        # Doubling (scheduled from each try's start: a gap is never shorter), then capped.
        assert gaps[1] >= 0.095 and gaps[2] >= 0.19 and gaps[3] >= 0.39 and gaps[4] >= 0.39
        assert core.retry_wait(core.config) == 0.4
        with got:
            n = len(times)
        core.on_obstacles(wall + [Box((3.0, 3.0, 0.5), (0.5, 0.5, 1.0), id='more')])
        with got:
            assert got.wait_for(lambda: len(times) >= n + 2, 20.0)
            t_new = times[n:n + 2]
        # A changed obstacle set: tried at once, then again after replan_min_interval.
        assert t_new[1] - t_new[0] < 0.3
    finally:
        core.stop()
