"""The decoding masks: under guided any policy flies a checked path; collision forbids
colliding segments and repeats only; syntax knows no geometry."""

import random

import pytest

from fm_planner_core.geometry import Box
from fm_planner_core.planning import PlanningProblem, create_planner, run_planner
from fm_planner_core.scenarios import PAPER_SCENARIOS, load_scenario, random_scenario
from fm_planner_llm.constrained import CornerGraph, DecodeState, DialectConstraint
from fm_planner_llm.parser import parse_dialect
from fm_planner_llm.prompt import dialect_answer, dialect_frame

MAX_CORNERS = 16


def random_policy_answer(problem: PlanningProblem, rng: random.Random,
                         goal_bias: float = 0.3) -> str | None:
    """Decode with the mask, choosing uniformly among the allowed words (a worst-case model)."""
    frame = dialect_frame(problem)
    c = DialectConstraint(CornerGraph.build(frame.problem), 'guided')
    state = DecodeState()
    corners = []
    while True:
        slots = MAX_CORNERS - len(corners)
        obstacles = c.obstacles(state, slots)
        goal = c.goal_allowed(state)
        if goal and (not obstacles or rng.random() < goal_bias):
            return dialect_answer(corners)
        if not obstacles:
            return None  # dead end: must never happen on a solvable problem
        i = rng.choice(obstacles)
        vertices = c.vertices(state, i, slots)
        assert vertices, 'an allowed obstacle must have an allowed corner'
        j = rng.choice(vertices)
        state.step_corner(i, j)
        corners.append((i, j))


def test_random_policy_under_the_guided_mask_always_reaches_the_goal_collision_free():
    """Property: on 150 random scenarios x 5 random walks, every answer is checked-valid."""
    rng = random.Random(0)
    vis = create_planner('visibility', max_arc_segments=1)
    n_checked = 0
    for seed in range(150):
        try:
            sc = random_scenario(50_000 + seed, n_obstacles=(2, 8), clearance=0.7)
        except RuntimeError:
            continue
        problem = sc.problem(clearance=0.7)
        solvable = run_planner(vis, problem, 10.0).ok
        for _ in range(5):
            text = random_policy_answer(problem, rng)
            if not solvable:
                continue
            assert text is not None, f'dead end on solvable scenario {seed}'
            parsed = parse_dialect(text, problem)
            assert parsed.ok, parsed.message
            assert problem.checker().path_free(parsed.waypoints), (seed, text)
            n_checked += 1
    assert n_checked > 500


@pytest.mark.parametrize('name', PAPER_SCENARIOS)
def test_paper_scenarios_are_solvable_and_allowed_words_are_free(name):
    problem = load_scenario(name).problem()
    frame = dialect_frame(problem)
    c = DialectConstraint(CornerGraph.build(frame.problem))
    assert c.solvable(MAX_CORNERS)
    start = DecodeState()
    checker = frame.problem.checker()
    for i in c.obstacles(start):
        for j in c.vertices(start, i):
            text = dialect_answer([(i, j)])
            xy = parse_dialect(text, frame.problem).waypoints[1]
            assert checker.segment_free(frame.problem.start, xy)


def test_guided_has_no_dead_end_where_the_collision_walk_gets_stuck():
    """A corner whose only way on is back the way it came is never offered.

    Obstacle o1 touches the east wall: its east corners lie outside the bounds, so an
    answer that walks down its west side (v6, v7) cannot get past it. The lookahead
    forbids v7 after v6 (nothing leads on from v7 without revisiting).
    """
    o0 = Box((-0.21, 4.79, 0.5), (1.0, 1.0, 1.0), id='o0')
    o1 = Box((2.23, -4.44, 0.5), (1.0, 1.0, 1.0), id='o1')
    problem = PlanningProblem((-2.7, 4.49, 0.5), (2.2, -3.04, 0.5), (o0, o1), clearance=0.7)
    frame = dialect_frame(problem)
    c = DialectConstraint(CornerGraph.build(frame.problem), 'guided')
    s = DecodeState()
    assert c.goal_allowed(s)
    i1 = [k for k, b in enumerate(frame.problem.obstacles) if b.id == 'o1'][0]
    assert 6 in c.vertices(s, i1)
    s.step_corner(i1, 6)
    assert 7 not in c.vertices(s, i1)
    for i in c.obstacles(s):
        for j in c.vertices(s, i):
            nxt = DecodeState(s.at)
            nxt.step_corner(i, j)
            assert c.goal_allowed(nxt) or c.obstacles(nxt), (i, j)


def test_walled_off_goal_is_not_solvable():
    wall = tuple(Box((x, 0.0, 0.5), (1.0, 1.0, 1.0), id=f'w{i}')
                 for i, x in enumerate((-2.5, -1.5, -0.5, 0.5, 1.5, 2.5)))
    problem = PlanningProblem((0.0, 6.0, 0.5), (0.0, -6.0, 0.5), wall)
    c = DialectConstraint(CornerGraph.build(dialect_frame(problem).problem))
    assert not c.solvable()
    assert not c.goal_allowed(DecodeState()) and c.obstacles(DecodeState()) == []


def test_slot_limit_is_respected():
    """With one corner left, only corners that see the goal directly are offered."""
    problem = load_scenario('s1').problem()
    frame = dialect_frame(problem)
    c = DialectConstraint(CornerGraph.build(frame.problem))
    s = DecodeState()
    g = c.graph
    for i in c.obstacles(s, slots=1):
        for j in c.vertices(s, i, slots=1):
            assert g.visible[CornerGraph.node(i, j), g.goal]
    assert c.obstacles(s, slots=0) == []


def _grammar_rules(grammar: str) -> dict:
    """node -> (goal allowed, {(i, j): next node}) of a gbnf_grammar (geometric modes)."""
    import re
    lines = grammar.strip().splitlines()
    assert lines[0] == 'root ::= " W" n0'
    rules = {}
    for line in lines[1:]:
        name, body = line.split(' ::= ')
        alts = {}
        for o, group in re.findall(r'" o(\d+)" \(([^)]*)\)', body):
            for v, nxt in re.findall(r'" v(\d+)" n(\d+)', group):
                alts[(int(o), int(v))] = int(nxt)
        rules[int(name[1:])] = (body.split(' | ')[0] == '" G"', alts)
    for _, alts in rules.values():
        assert all(nxt in rules for nxt in alts.values()), 'undefined rule'
    return rules


def _accepts(rules, corners) -> bool:
    node = 0
    for ij in corners:
        if ij not in rules[node][1]:
            return False
        node = rules[node][1][ij]
    return rules[node][0]


@pytest.mark.parametrize('name', ['s1', 's2', 'obs4', 'obs5'])
def test_guided_grammar_walks_are_collision_free_and_terminate(name):
    from fm_planner_llm.constrained import gbnf_grammar
    problem = load_scenario(name).problem()
    frame = dialect_frame(problem)
    graph = CornerGraph.build(frame.problem)
    rules = _grammar_rules(gbnf_grammar(DialectConstraint(graph, 'guided')))
    rng = random.Random(1)
    for _ in range(200):  # random sentences: each ends in G (no dead end, no loop)
        node, corners = 0, []
        while True:
            goal, alts = rules[node]
            if goal and (not alts or rng.random() < 0.3):
                break
            assert alts, f'dead end at node {node}'
            ij = rng.choice(sorted(alts))
            corners.append(ij)
            node = alts[ij]
            assert len(corners) <= len(rules), 'a loop'
        parsed = parse_dialect(dialect_answer(corners), problem)
        assert parsed.ok and problem.checker().path_free(parsed.waypoints), corners
    # the exact shortest path (visibility planner, octagons) is a sentence
    best = run_planner(create_planner('visibility', max_arc_segments=1), problem, 10.0)
    inv = {o: k for k, o in enumerate(frame.order)}
    assert _accepts(rules, [(inv[i], j) for i, j in best.info['vertex_ids']])


def test_collision_mask_allows_exactly_the_free_unvisited_corners():
    """collision: a corner is allowed iff the segment to it is free and it was not named;
    distance to the goal plays no part (corners farther from the goal are offered)."""
    problem = load_scenario('obs5').problem()
    frame = dialect_frame(problem)
    graph = CornerGraph.build(frame.problem)
    c = DialectConstraint(graph, 'collision')
    guided = DialectConstraint(graph, 'guided')
    checker = frame.problem.checker()
    rng = random.Random(3)
    farther = 0
    for _ in range(20):
        s = DecodeState()
        for _ in range(6):
            allowed = {(i, j) for i in c.obstacles(s) for j in c.vertices(s, i)}
            for i in range(graph.n_obstacles):
                for j in range(8):
                    n = CornerGraph.node(i, j)
                    want = bool(graph.visible[s.at, n]) and n not in s.visited
                    assert ((i, j) in allowed) == want, (s.at, i, j)
            assert c.goal_allowed(s) == bool(graph.visible[s.at, graph.goal])
            farther += sum(guided.cost_to_go[CornerGraph.node(i, j)]
                           >= guided.cost_to_go[s.at] for i, j in allowed)
            if not allowed:
                break
            i, j = rng.choice(sorted(allowed))
            a = graph.points[s.at]
            s.step_corner(i, j)
            assert checker.segment_free((*a, 0.5), (*graph.points[s.at], 0.5))
    assert farther > 0, 'collision must not know the distance to the goal'


def test_syntax_mask_knows_no_geometry():
    """syntax: every corner of every existing obstacle, G at any time, no graph built;
    the corner budget still ends the answer."""
    problem = load_scenario('obs5').problem()
    frame = dialect_frame(problem)
    c = DialectConstraint.for_problem(frame.problem, 'syntax')
    assert c.graph is None
    s = DecodeState()
    assert c.obstacles(s) == list(range(len(frame.problem.obstacles)))
    assert c.vertices(s, 0) == list(range(8)) and c.goal_allowed(s)
    assert c.allowed_words(s, None, slots=0) == ['G']


def test_deprecated_names_resolve_with_a_warning():
    from fm_planner_llm.constrained import resolve_decoding
    with pytest.warns(DeprecationWarning):
        assert resolve_decoding('visible') == 'guided'
    with pytest.warns(DeprecationWarning):
        assert resolve_decoding('grammar') == 'syntax'
    assert resolve_decoding('collision') == 'collision'
    with pytest.raises(ValueError):
        resolve_decoding('beam')


def test_collision_grammar_is_the_visibility_graph_without_memory():
    """The llama.cpp grammar of collision: from every reachable corner, exactly the
    corners in sight (repeats included: a grammar has no memory) and G when in sight."""
    from fm_planner_llm.constrained import gbnf_grammar
    problem = load_scenario('obs4').problem()
    frame = dialect_frame(problem)
    graph = CornerGraph.build(frame.problem)
    rules = _grammar_rules(gbnf_grammar(DialectConstraint(graph, 'collision')))
    for node, (goal, alts) in rules.items():
        assert goal == bool(graph.visible[node, graph.goal]) or (not alts and goal)
        want = {(i, j) for i in range(graph.n_obstacles) for j in range(8)
                if graph.visible[node, CornerGraph.node(i, j)]}
        assert set(alts) == want, node


def test_syntax_grammar_is_the_dialect():
    from fm_planner_llm.constrained import gbnf_grammar
    c = DialectConstraint(None, 'syntax', n_obstacles=3)
    g = gbnf_grammar(c)
    assert g.startswith('root ::= " W" pair{0,16} " G"') and 'obs ::= "o0" | "o1" | "o2"\n' in g
