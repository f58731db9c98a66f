"""llm_local with the shipped small planner model: loads, plans, honours deadlines."""

import json
import math
import subprocess
import sys

import pytest

from fm_planner_core.geometry import Box
from fm_planner_core.planning import (ErrorCode, PlanningProblem, create_planner,
                                      run_planner)
from fm_planner_core.scenarios import PAPER_SCENARIOS, load_scenario
from fm_planner_llm.backends.local import DEFAULT_MODEL_DIR


def test_importing_the_package_does_not_import_torch():
    code = ('import sys, fm_planner_llm, fm_planner_llm.parser, fm_planner_llm.prompt, '
            'fm_planner_llm.refine, fm_planner_llm.sampling, fm_planner_llm.dataset, '
            'fm_planner_llm.tokenizer, fm_planner_llm.train, fm_planner_llm.evaluate; '
            'assert "torch" not in sys.modules and "transformers" not in sys.modules, '
            'sorted(m for m in sys.modules if m.startswith(("torch", "transformers")))')
    subprocess.run([sys.executable, '-c', code], check=True)


def test_shipped_model_files():
    d = DEFAULT_MODEL_DIR
    for f in ('config.json', 'model.safetensors', 'tokenizer.model', 'tokenizer_config.json',
              'generation_config.json', 'fmp.json', 'README.md'):
        assert (d / f).is_file(), f
    assert (d / 'model.safetensors').stat().st_size <= 20 * 2 ** 20
    assert json.loads((d / 'fmp.json').read_text())['fmp_format'] == 'dialect'
    cfg = json.loads((d / 'config.json').read_text())
    assert cfg['architectures'] == ['LlamaForCausalLM']


def test_shipped_tokenizer_one_token_per_word():
    pytest.importorskip('transformers')
    from fm_planner_llm.tokenizer import load_tokenizer, task_words
    tok = load_tokenizer(DEFAULT_MODEL_DIR)
    for w in task_words():
        assert len(tok.encode(w, add_special_tokens=False)) == 1, w
    text = 'S 0.0 6.0 G 0.0 -7.0 C 0.7 o0 0.0 -1.5 0.0 o1 0.0 -5.5 0.0 > W o0 v1 o1 v2 G'
    assert tok.decode(tok.encode(text, add_special_tokens=False)) == text



def test_default_is_one_torch_thread():
    """A planner shares its cores with the flight: by default the backend runs torch on
    one thread (torch's own default, one per core, made queries 15-50x slower on a loaded
    2-core machine); 0 leaves torch's default alone."""
    torch = pytest.importorskip('torch')
    before = torch.get_num_threads()
    try:
        torch.set_num_threads(2)
        create_planner('llm_local', samples=1)
        assert torch.get_num_threads() == 1
        torch.set_num_threads(2)
        create_planner('llm_local', samples=1, threads=0)
        assert torch.get_num_threads() == 2
    finally:
        torch.set_num_threads(before)

@pytest.fixture(scope='module')
def planner():
    pytest.importorskip('torch')
    return create_planner('llm_local', samples=4, threads=1)


def test_shipped_model_plans_s1_collision_free(planner):
    problem = load_scenario('s1').problem()
    res = run_planner(planner, problem, timeout=30.0)
    assert res.ok, res.message
    assert problem.checker().path_free(res.path)
    assert res.path[0] == problem.start and res.path[-1] == pytest.approx(problem.goal)
    assert res.raw_output.startswith('W') and res.raw_output.endswith('G')
    assert res.info['samples'] == 4 and 1 <= res.info['valid_samples'] <= 4
    assert isinstance(res.info['raw_valid'], bool) and res.info['latency'] > 0.0
    assert res.planner_id == 'llm_local' and not res.fallback_used


@pytest.mark.parametrize('name', PAPER_SCENARIOS + ('t1',))
def test_paper_scenarios_give_checked_paths_or_typed_failures(planner, name):
    problem = load_scenario(name).problem()
    res = run_planner(planner, problem, timeout=30.0)
    if res.ok:
        assert problem.checker().path_free(res.path)
    else:
        assert res.error in (ErrorCode.NO_VALID_PATH, ErrorCode.TIMEOUT) and res.raw_output


def test_same_seed_same_plan(planner):
    problem = load_scenario('obs4').problem()
    a = run_planner(planner, problem, timeout=30.0)
    b = run_planner(planner, problem, timeout=30.0)
    assert a.raw_output == b.raw_output and a.path == b.path


def test_deadline_gives_timeout_and_fallback_recovers(planner):
    problem = load_scenario('s2').problem()
    res = run_planner(planner, problem, timeout=1e-4)
    assert res.error == ErrorCode.TIMEOUT and not res.path
    fb = run_planner(planner, problem, timeout=1e-4, fallback=create_planner('visibility'))
    # the fallback gets its own budget... of 0.1 ms too: it either made it or timed out
    assert fb.fallback_used and fb.planner_id == 'visibility'
    fb = run_planner(create_planner('llm_local', samples=1, max_new_tokens=1), problem,
                     timeout=30.0, fallback=create_planner('visibility'))
    assert fb.ok and (fb.fallback_used or fb.planner_id == 'llm_local')


def test_impossible_problem_is_a_typed_failure_with_raw_text(planner):
    wall = tuple(Box((x, 0.0, 0.5), (1.0, 1.0, 1.0), id=f'w{i}')
                 for i, x in enumerate((-2.5, -1.5, -0.5, 0.5, 1.5, 2.5)))
    problem = PlanningProblem((0.0, 6.0, 0.5), (0.0, -6.0, 0.5), wall)
    res = run_planner(planner, problem, timeout=30.0)
    # the collision mask (the default) sees the wall before generating anything
    assert res.error == ErrorCode.NO_VALID_PATH and not res.path
    assert 'walled off' in res.message and res.raw_output == 'W'
    free = create_planner('llm_local', samples=4, threads=1, decoding='syntax',
                          critique_rounds=0)
    res = run_planner(free, problem, timeout=30.0)
    assert res.error == ErrorCode.NO_VALID_PATH and not res.path
    assert res.raw_output.count('W') == 4  # every sample's text
    # with critique rounds (whether they run depends on the model's first answer): the
    # texts of every round, 4 per round
    res = run_planner(create_planner('llm_local', samples=4, threads=1, decoding='syntax'),
                      problem, timeout=30.0)
    assert res.error == ErrorCode.NO_VALID_PATH and not res.path
    assert res.raw_output.count('W') in (4, 8, 12)


def test_too_many_obstacles_is_a_typed_failure(planner):
    boxes = tuple(Box((-2.5 + 1.2 * (i % 5), -5.0 + 2.0 * (i // 5), 0.5), (0.3, 0.3, 0.3),
                      id=f'b{i}') for i in range(20))
    problem = PlanningProblem((0.0, 7.5, 0.5), (0.0, -7.5, 0.5), boxes, clearance=0.2)
    res = run_planner(planner, problem, timeout=30.0)
    assert res.error == ErrorCode.NO_VALID_PATH and 'at most 16' in res.message


@pytest.mark.parametrize('kw', [{'samples': 0}, {'temperature': -1.0}, {'max_new_tokens': -1},
                                {'model_path': '/nonexistent/model'}, {'decoding': 'beam'},
                                {'beam': 0}, {'beam': 17}])
def test_bad_parameters_are_backend_unavailable(kw):
    pytest.importorskip('torch')
    from fm_planner_core.planning import PlanningError
    with pytest.raises(PlanningError) as e:
        create_planner('llm_local', **kw)
    assert e.value.code == ErrorCode.BACKEND_UNAVAILABLE


def test_nan_request_is_rejected_before_the_model(planner):
    problem = load_scenario('s1').problem().with_(start=(math.nan, 6.0, 0.5))
    res = run_planner(planner, problem, timeout=30.0)
    assert res.error == ErrorCode.INVALID_REQUEST


@pytest.fixture(scope='module')
def guided():
    pytest.importorskip('torch')
    return create_planner('llm_local', samples=4, threads=1, decoding='guided')


@pytest.mark.parametrize('name', PAPER_SCENARIOS)
def test_guided_decoding_every_sample_reaches_the_goal_collision_free(guided, name):
    """guided (shortest-path progress in the mask): every sample reaches G and is
    collision-free unrepaired, whatever the model prefers."""
    problem = load_scenario(name).problem()
    res = run_planner(guided, problem, timeout=30.0)
    assert res.ok and res.info['decoding'] == 'guided'
    assert res.info['raw_valid_samples'] == res.info['samples'] == 4
    assert not res.info['repaired'] and problem.checker().path_free(res.waypoints)


@pytest.mark.parametrize('name', PAPER_SCENARIOS)
def test_collision_decoding_answers_that_reach_the_goal_are_collision_free(planner, name):
    """collision (the default): the mask forbids colliding segments and repeats but not
    detours, so a sample may end in a dead end (no G); those that reach G are raw-valid,
    and the model's chosen answer is on the paper scenarios."""
    from fm_planner_llm.parser import parse_dialect
    problem = load_scenario(name).problem()
    res = run_planner(planner, problem, timeout=30.0)
    assert res.ok and res.info['decoding'] == 'collision' and res.info['raw_valid']
    checker = problem.checker()
    for text in res.info['texts']:
        corners = text.split()[1:-1] if text.endswith('G') else None
        if corners is None:
            continue  # a dead end: the answer stops without G
        assert len(set(zip(corners[::2], corners[1::2]))) == len(corners) // 2, text
        assert checker.path_free(parse_dialect(text, problem).waypoints), text


def test_deprecated_decoding_names_are_aliases_with_a_warning():
    pytest.importorskip('torch')
    with pytest.warns(DeprecationWarning, match="'visible' is deprecated: it is 'guided'"):
        p = create_planner('llm_local', samples=1, threads=1, decoding='visible')
    assert p.decoding == 'guided'
    with pytest.warns(DeprecationWarning, match="'grammar' is deprecated: it is 'syntax'"):
        p = create_planner('llm_local', samples=1, threads=1, decoding='grammar')
    assert p.decoding == 'syntax'


def test_shipped_tokenizer_has_byte_fallback():
    """Any text tokenizes (llama.cpp aborts on a character outside an SPM vocabulary)."""
    pytest.importorskip('transformers')
    from fm_planner_llm.tokenizer import load_tokenizer
    tok = load_tokenizer(DEFAULT_MODEL_DIR)
    ids = tok.encode('S 0.0\nG é', add_special_tokens=False)
    assert tok.unk_token_id not in ids
    assert tok.decode(ids) == 'S 0.0\nG é'
