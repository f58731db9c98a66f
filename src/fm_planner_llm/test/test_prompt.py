"""Prompt builder: paper prompt from template files, JSON answers, the small-model dialect."""

import json
import math

import pytest

from fm_planner_core.geometry import Box
from fm_planner_core.planning import PlanningProblem
from fm_planner_core.scenarios import load_scenario
from fm_planner_llm import prompt
from fm_planner_llm.parser import parse_response
from fm_planner_llm.tokenizer import task_words


def test_templates_are_data_files():
    for name in ('system', 'user', 'obstacle', 'few_shot_intro'):
        assert (prompt.TEMPLATE_DIR / f'{name}.txt').is_file()
    assert 'drone' in prompt.system_prompt()


def test_user_prompt_carries_the_whole_problem():
    problem = load_scenario('s2').problem()
    text = prompt.user_prompt(problem)
    assert 'P_s: [0.0, 6.0, 0.5]' in text and 'P_g: [-2.5, -7.0, 0.5]' in text
    for o in problem.obstacles:
        assert prompt.format_point(o.center) in text and o.id in text
    assert 'size [1.0, 1.0, 1.0]' in text
    assert 'x in [-3.0, 3.0], y in [-8.0, 8.0], z in [0.0, 3.0]' in text
    assert 'at least 0.7 m from every obstacle surface' in text and '{"waypoints"' in text
    centre = prompt.user_prompt(problem.with_(mode='center', clearance=1.2))
    assert 'at least 1.2 m from every obstacle centre' in centre


def test_no_obstacles_is_said_explicitly():
    problem = PlanningProblem((0.0, 6.0, 0.5), (0.0, -6.0, 0.5))
    assert '(none)' in prompt.user_prompt(problem)


def test_answer_json_round_trips_through_the_parser():
    wps = [(0.0, 6.0, 0.5), (1.234567, -1.5, 0.5), (0.0, -7.0, 0.5)]
    text = prompt.answer_json(wps)
    assert json.loads(text)['waypoints'][1] == [1.23, -1.5, 0.5]
    parsed = parse_response(text)
    assert parsed.ok and parsed.waypoints[1] == (1.23, -1.5, 0.5)


def test_few_shot_messages_alternate_and_are_solved_examples():
    problem = load_scenario('s1').problem()
    examples = prompt.few_shot_examples(2, clearance=0.7)
    msgs = prompt.build_messages(problem, examples)
    assert [m['role'] for m in msgs] == ['system', 'user', 'assistant', 'user', 'assistant',
                                         'user']
    for (ex_problem, _), answer in zip(examples, (msgs[2], msgs[4])):
        parsed = parse_response(answer['content'], ex_problem)
        assert parsed.ok and ex_problem.checker().path_free(parsed.waypoints)
    assert msgs[-1]['content'] == prompt.user_prompt(problem)


def test_chat_example_is_sft_ready():
    problem = load_scenario('s1').problem()
    rec = prompt.chat_example(problem, [problem.start, problem.goal])
    assert [m['role'] for m in rec['messages']] == ['system', 'user', 'assistant']
    json.dumps(rec)


def test_dialect_prompt_words_are_single_tokens():
    frame = prompt.dialect_frame(load_scenario('obs5').problem())
    words = prompt.dialect_prompt(frame).split()
    vocab = set(task_words())
    assert all(w in vocab for w in words)
    assert words[:3] == ['S', '0.0', '6.0'] and words[-1] == '>'
    assert words.count('o0') == 1 and 'o4' in words and 'o5' not in words


def test_dialect_order_is_canonical():
    problem = load_scenario('obs5').problem()
    shuffled = problem.with_(obstacles=tuple(reversed(problem.obstacles)))
    a, b = prompt.dialect_frame(problem), prompt.dialect_frame(shuffled)
    assert prompt.dialect_prompt(a) == prompt.dialect_prompt(b)
    ys = [o.center[1] for o in a.problem.obstacles]
    assert ys == sorted(ys, reverse=True)
    assert [problem.obstacles[i] for i in a.order] == list(a.problem.obstacles)


def test_dialect_mirrors_when_the_goal_is_north():
    problem = load_scenario('t1').problem()   # start y = 1.0, goal y = 6.3
    frame = prompt.dialect_frame(problem)
    assert frame.flip_y
    assert frame.problem.start[1] == -1.0 and frame.problem.goal[1] == -6.3
    assert frame.to_original((0.5, -6.3, 0.6)) == (0.5, 6.3, 0.6)


def test_lateral_offset_sign_and_magnitude():
    # travelling south (-y): +x (east) is the left-hand side
    assert prompt.lateral_offset((0, 6), (0, -7), (1.0, 0.0)) == pytest.approx(1.0)
    assert prompt.lateral_offset((0, 6), (0, -7), (-2.0, 3.0)) == pytest.approx(-2.0)
    assert prompt.lateral_offset((0, 0), (3, 4), (0, 5)) == pytest.approx(3.0)
    assert math.isfinite(prompt.lateral_offset((1, 1), (1, 1), (2, 2)))


def test_dialect_answer_and_limits():
    assert prompt.dialect_answer([]) == 'W G'
    assert prompt.dialect_answer([(2, 5), (0, 1)]) == 'W o2 v5 o0 v1 G'
    with pytest.raises(ValueError):
        prompt.dialect_answer([(0, 8)])
    many = tuple(Box((-2.5 + 0.5 * (i % 10), -6.0 + 1.5 * (i // 10), 0.5), (0.2, 0.2, 0.2))
                 for i in range(17))
    with pytest.raises(ValueError, match='at most 16'):
        prompt.dialect_prompt(prompt.dialect_frame(
            PlanningProblem((0.0, 7.5, 0.5), (0.0, -7.5, 0.5), many)))
