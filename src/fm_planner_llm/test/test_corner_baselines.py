"""The model-free baselines corner_random and corner_argmin: registered planners that
answer in the dialect under the same mask and go through the model's selection path."""

import pytest

from fm_planner_core.params import defaults
from fm_planner_core.planning import available_planners, create_planner, run_planner
from fm_planner_core.scenarios import PAPER_SCENARIOS, load_scenario


def test_registered_with_parameter_schemas():
    for pid in ('corner_random', 'corner_argmin'):
        assert pid in available_planners()
        p = create_planner(pid)
        assert defaults(p.param_schema) == {'decoding': 'collision', 'seed': 0, 'samples': 4}
    with pytest.raises(Exception):
        create_planner('corner_random', decoding='beam')


@pytest.mark.parametrize('name', PAPER_SCENARIOS)
def test_argmin_is_the_optimum_where_the_mask_allows_it(name):
    """collision and guided: least segment + exact cost-to-go = the visibility optimum
    (octagons); syntax allows the straight line, which argmin then takes."""
    problem = load_scenario(name).problem()
    best = run_planner(create_planner('visibility', max_arc_segments=1), problem, 10.0)
    for mode in ('collision', 'guided'):
        res = run_planner(create_planner('corner_argmin', decoding=mode), problem, 10.0)
        assert res.ok and res.report.raw_valid and not res.report.repaired
        assert res.report.raw_length == pytest.approx(best.length, rel=1e-6)
        assert res.report.decoding == mode and res.report.planner_used == 'corner_argmin'
    res = run_planner(create_planner('corner_argmin', decoding='syntax'), problem, 10.0)
    assert set(res.info['texts']) == {'W G'}


def test_random_is_seeded_and_goes_through_the_shared_selection():
    problem = load_scenario('obs5').problem()
    a = run_planner(create_planner('corner_random', seed=3), problem, 10.0)
    b = run_planner(create_planner('corner_random', seed=3), problem, 10.0)
    c = run_planner(create_planner('corner_random', seed=4), problem, 10.0)
    assert a.info['texts'] == b.info['texts'] != c.info['texts']
    assert a.info['samples'] == 4 and len(a.info['texts']) == 4
    # under guided every walk reaches the goal collision-free: the mask routes
    g = run_planner(create_planner('corner_random', decoding='guided', samples=8), problem,
                    10.0)
    assert g.info['raw_valid_samples'] == 8 and g.report.raw_valid
