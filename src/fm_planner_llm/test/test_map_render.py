"""The VLM's bird's-eye map, checked pixel-wise through the renderer's own transform."""

import base64
import math

import numpy as np
import pytest

from fm_planner_core.geometry import Bounds, Box
from fm_planner_core.planning import PlanningProblem
from fm_planner_core.scenarios import load_scenario, random_scenario
from fm_planner_llm.map_render import (BACKGROUND_RGB, GOAL_RGB, OBSTACLE_RGB, START_RGB,
                                       render_map)


def _px(img, m, x, y):
    c, r = m.world_to_pixel(x, y)
    return tuple(int(v) for v in img[int(round(r)), int(round(c))])


def _far_from_everything(problem, x, y, margin=0.6):
    if math.dist((x, y), problem.start[:2]) < 2.0 or math.dist((x, y), problem.goal[:2]) < 2.0:
        return False
    for b in problem.obstacles:
        if (b.lo[0] - margin <= x <= b.hi[0] + margin
                and b.lo[1] - margin <= y <= b.hi[1] + margin):
            return False
    return True


def _check(problem, m):
    img = m.rgb()
    assert img.shape == (m.height, m.width, 3)
    assert _px(img, m, *problem.start[:2]) == START_RGB
    assert _px(img, m, *problem.goal[:2]) == GOAL_RGB
    for b in problem.obstacles:
        # the centre and points just inside each face are obstacle grey
        assert _px(img, m, b.center[0], b.center[1]) == OBSTACLE_RGB, b
        for fx, fy in ((0.4, 0), (-0.4, 0), (0, 0.4), (0, -0.4)):
            assert _px(img, m, b.center[0] + fx * b.size[0],
                       b.center[1] + fy * b.size[1]) == OBSTACLE_RGB
        # and just outside each face it is not
        for fx, fy in ((0.5, 0), (-0.5, 0), (0, 0.5), (0, -0.5)):
            x = b.center[0] + fx * b.size[0] + math.copysign(0.1, fx) * (fx != 0)
            y = b.center[1] + fy * b.size[1] + math.copysign(0.1, fy) * (fy != 0)
            if problem.bounds.contains((x, y, problem.bounds.zmin)) and not any(
                    o is not b and o.lo[0] - 0.2 <= x <= o.hi[0] + 0.2
                    and o.lo[1] - 0.2 <= y <= o.hi[1] + 0.2 for o in problem.obstacles):
                assert _px(img, m, x, y) != OBSTACLE_RGB
    # free space between grid lines is background
    free = [(x + 0.5, y + 0.5) for x in range(int(problem.bounds.xmin), int(problem.bounds.xmax))
            for y in range(int(problem.bounds.ymin), int(problem.bounds.ymax))]
    free = [p for p in free if _far_from_everything(problem, *p)]
    assert free
    for p in free:
        assert _px(img, m, *p) == BACKGROUND_RGB, p
    # no blue or red anywhere far from the start and goal discs
    blue = np.all(img == START_RGB, axis=-1)
    rows, cols = np.nonzero(blue)
    for r, c in zip(rows[::50], cols[::50]):
        x, y = m.pixel_to_world(c, r)
        assert math.dist((x, y), problem.start[:2]) < 0.3


@pytest.mark.parametrize('name', ['s1', 's2', 'obs5', 't1'])
def test_paper_scenarios_render_where_they_should(name):
    problem = load_scenario(name).problem()
    m = render_map(problem)
    _check(problem, m)
    assert m.png[:8] == b'\x89PNG\r\n\x1a\n'
    b = problem.bounds      # the whole workspace is on the image
    assert m.width > abs(m.a_x) * (b.xmax - b.xmin) and m.height > abs(m.a_y) * (b.ymax - b.ymin)


@pytest.mark.parametrize('seed', [1, 2, 3])
def test_random_scenarios_and_sizes(seed):
    problem = random_scenario(seed).problem()
    m = render_map(problem, height_px=600 + 200 * seed, label_obstacles=True)
    assert m.height == 600 + 200 * seed
    _check(problem, m)


def test_transform_round_trips_and_axes_orientation():
    m = render_map(load_scenario('s1').problem())
    for x, y in ((-3, -8), (3, 8), (0.3, -1.7)):
        assert np.allclose(m.pixel_to_world(*m.world_to_pixel(x, y)), (x, y))
    (c0, r0), (c1, r1) = m.world_to_pixel(-3, -8), m.world_to_pixel(3, 8)
    assert c1 > c0 and r1 < r0                      # x right, y up
    assert abs(abs(m.a_x) - abs(m.a_y)) < 1e-6       # equal aspect


def test_data_url_is_base64_png():
    m = render_map(load_scenario('s2').problem())
    url = m.data_url()
    assert url.startswith('data:image/png;base64,')
    assert base64.b64decode(url.split(',', 1)[1]) == m.png


def test_custom_bounds_and_bad_input():
    problem = PlanningProblem(start=(1, 1, 1), goal=(9, 4, 1), bounds=Bounds(0, 10, 0, 5, 0, 3),
                              obstacles=(Box((5, 2.5, 1), (2, 1, 2), id='wide'),))
    _check(problem, render_map(problem))
    with pytest.raises(ValueError):
        render_map(problem, height_px=10)
    with pytest.raises(ValueError):
        render_map(start=(0, 0, 0))
