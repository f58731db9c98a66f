"""The shipped model's own skill, measured against the model-free baseline under the same
mask: a test that a randomly initialised model of the same shape fails.

Two criteria on 100 seeded held-out scenarios (seeds from EVAL_SEED_BASE, disjoint from
training and validation), one answer per query (the model's greedy one, corner_random's
first walk):

* ``syntax`` (the grammar only: the model alone): the model's raw validity (its answer
  as decoded, collision-free before any repair) is at least 3x corner_random's;
* ``collision`` (free, unvisited corners; nothing about the goal: the route is the
  model's): the model's raw path length over the optimum, mean over raw-valid answers,
  is below 0.7x corner_random's, and at most 1.2.

And a floor, so that a regression of the shipped weights fails: greedy ``syntax`` raw
validity on the same 100 scenarios >= :data:`SYNTAX_GREEDY_FLOOR` (the value measured
for the shipped weights minus a margin; see the model card).
"""

import json
import shutil

import pytest

from fm_planner_core.planning import create_planner, run_planner
from fm_planner_llm.backends.local import DEFAULT_MODEL_DIR
from fm_planner_llm.evaluate import heldout_problems

N_SCENARIOS = 100
#: Greedy ``syntax`` raw validity the shipped model must keep on the 100 scenarios:
#: measured for the shipped weights (MEASURED_SYNTAX_GREEDY), minus 5 points of margin
#: (the decoding is deterministic; the margin is for numerics across torch builds and
#: CPUs).
MEASURED_SYNTAX_GREEDY = 0.71   # run 8, 2026-12-25 (run 7: 0.72, run 6: 0.68, run 5: 0.58)
SYNTAX_GREEDY_FLOOR = MEASURED_SYNTAX_GREEDY - 0.05


@pytest.fixture(scope='module')
def problems():
    return heldout_problems(N_SCENARIOS, clearance=0.7)


def _measure(planner, problems) -> tuple[float, float]:
    """(raw validity, mean raw PL / optimum over raw-valid answers) of the first answers."""
    valid, ratios = 0, []
    for _, problem, ref in problems:
        res = run_planner(planner, problem, 30.0)
        if res.info.get('greedy_raw_valid'):
            valid += 1
            ratios.append(res.report.raw_length / ref)
    return valid / len(problems), (sum(ratios) / len(ratios) if ratios else float('inf'))


def merit(model_path: str, problems) -> dict:
    """The two criteria (module docstring) for the model at ``model_path``."""
    out = {}
    for mode in ('syntax', 'collision'):
        model = create_planner('llm_local', model_path=model_path, samples=1, threads=1,
                               decoding=mode, critique_rounds=0)
        rand = create_planner('corner_random', samples=1, seed=0, decoding=mode)
        out[mode] = {'model': _measure(model, problems), 'random': _measure(rand, problems)}
    s, c = out['syntax'], out['collision']
    out['syntax_ok'] = s['model'][0] >= 3 * s['random'][0] and s['model'][0] > 0
    out['collision_ok'] = (c['model'][1] < 0.7 * c['random'][1] and c['model'][1] <= 1.2)
    out['floor_ok'] = s['model'][0] >= SYNTAX_GREEDY_FLOOR
    return out


def test_the_shipped_model_beats_the_random_policy_under_the_same_mask(problems):
    pytest.importorskip('torch')
    m = merit('', problems)
    assert m['syntax_ok'], m
    assert m['collision_ok'], m
    assert m['floor_ok'], (m['syntax']['model'][0], SYNTAX_GREEDY_FLOOR)


def random_weights_model(dst) -> str:
    """A randomly initialised model of the shipped model's shape, tokenizer and format."""
    import torch
    from transformers import AutoConfig, AutoModelForCausalLM
    for f in DEFAULT_MODEL_DIR.iterdir():
        if f.is_file() and f.suffix != '.safetensors' and f.name != 'README.md':
            shutil.copy(f, dst / f.name)
    torch.manual_seed(0)
    model = AutoModelForCausalLM.from_config(AutoConfig.from_pretrained(DEFAULT_MODEL_DIR))
    model.save_pretrained(dst, safe_serialization=True)
    n = sum(p.numel() for p in model.parameters())
    shipped = json.loads((DEFAULT_MODEL_DIR / 'train_log.json').read_text())['parameters']
    assert n == shipped, (n, shipped)
    return str(dst)


def test_a_random_weights_model_of_the_same_shape_fails_both_criteria(problems, tmp_path):
    """The criteria measure training, not the mask: untrained weights meet neither."""
    pytest.importorskip('torch')
    m = merit(random_weights_model(tmp_path), problems)
    assert not m['syntax_ok'], m
    assert not m['collision_ok'], m
    assert not m['floor_ok'], m
