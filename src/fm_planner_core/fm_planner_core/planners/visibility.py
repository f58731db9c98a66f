"""Exact shortest polyline around inflated obstacles: the reference planner (id ``visibility``).

The vehicle centre must stay ``clearance`` [m] away from every box (surface mode) or
box centre (centre mode). In a horizontal plane that forbidden zone is a rounded
rectangle (surface) or a disc (centre). Each zone is replaced by a *circumscribed*
polygon, so any path along the polygon is valid; the shortest path among such
polygons runs from start to goal through polygon vertices (a visibility graph),
found here with A* (:meth:`CornerGraph.shortest_path`). Edges are checked against the true zones, not the
polygons, so the polygons only choose where a path may bend.

Optimality: with ``arc_segments = k`` the path is the exact shortest path among the
circumscribed polygons. Against the true rounded zones it can be longer: wrapping a
quarter turn of a corner costs ``c [4 tan(pi/(8k)) + 2 (k - 1) tan(pi/(4k))]`` along
the polygon instead of the arc's ``c pi / 2``, i.e. for k = 1 at most
``(4 tan(22.5 deg) - pi/2) c ~= 0.086 c`` per quarter turn (6 cm at c = 0.7 m),
shrinking quadratically with k.

The graph, its visibility and the search are those of
:mod:`fm_planner_core.corner_graph` (shared with the constrained decoder and the
refiner); the polygons and their fixed vertex ordering (used by training-data labels)
are :func:`~fm_planner_core.corner_graph.inflated_vertices`, re-exported here.

3D: the path lies in the plane of the start (linear in z when the goal's altitude
differs). A box whose z-range misses the altitude interval [z_start, z_goal] by dz
blocks a disc of radius ``sqrt(c^2 - dz^2)`` in that plane (nothing when dz >= c);
this is conservative over the whole interval. The result is re-checked in 3D.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ..corner_graph import EPSILON, CornerGraph, inflated_vertices, zone_corners
from ..params import ParamSpec
from ..planning import (Deadline, ErrorCode, Planner, PlanningError, PlanningProblem,
                        PlanResult)
from .planar import PlanarWorld

__all__ = ['EPSILON', 'VisibilityPlanner', 'inflated_vertices']


class VisibilityPlanner(Planner):
    """Shortest path through the vertices of circumscribed clearance polygons.

    Parameters (keyword arguments):
        arc_segments (int, default 1): polygon edges per 90 deg of a rounded corner
            (surface mode) / per quadrant of a disc (centre mode); 1 = octagons.
        max_arc_segments (int, default 8): when no path exists with ``arc_segments``,
            retry with twice as many, up to this many. A narrow gap between two
            zones can be passable although every coarse polygon vertex in it lies in
            the neighbour's zone; finer polygons hug the zones and find it. Set it to
            ``arc_segments`` to never refine (fixed vertex ids).
            ``info['arc_segments']`` says which resolution produced the path.

    ``result.info['vertex_ids']`` holds ``(obstacle_index, vertex_index)`` for each
    interior waypoint (indices into ``problem.obstacles`` and into
    :func:`inflated_vertices`).
    """

    id = 'visibility'
    param_schema = (
        ParamSpec('arc_segments', 1, 'polygon edges per 90 deg of a rounded corner '
                  '(1 = octagon)', 1, 32),
        ParamSpec('max_arc_segments', 8, 'refine the polygons (x2) up to this when no path '
                  'is found (narrow gaps)', 1, 64),
    )

    def __init__(self, arc_segments: int = 1, max_arc_segments: int = 8, **params):
        super().__init__(arc_segments=arc_segments, max_arc_segments=max_arc_segments,
                         **params)
        if int(arc_segments) < 1:
            raise ValueError(f'arc_segments must be >= 1, got {arc_segments}')
        self.arc_segments = int(arc_segments)
        self.max_arc_segments = max(int(max_arc_segments), self.arc_segments)

    def plan(self, problem: PlanningProblem, deadline: Deadline) -> PlanResult:
        k = self.arc_segments
        while True:
            try:
                return self._plan_k(problem, deadline, k)
            except PlanningError as exc:
                if exc.code != ErrorCode.NO_VALID_PATH or 2 * k > self.max_arc_segments:
                    raise
                k *= 2

    def _plan_k(self, problem: PlanningProblem, deadline: Deadline, k: int) -> PlanResult:
        start = np.asarray(problem.start, dtype=float)
        goal = np.asarray(problem.goal, dtype=float)
        world = PlanarWorld(problem)
        # Straight line first: the common easy case.
        if world.segments_free(start[None, :2], goal[None, :2])[0]:
            return self._result(world, problem, [start, goal], [], 0, k)
        deadline.check('visibility graph')
        # Nodes: 0 = start, 1 = goal, then the polygon vertices at the zones' radii.
        corners, ids = zone_corners(world, problem.obstacles, k, problem.mode)
        graph = CornerGraph.build(world, [start[:2], goal[:2]] + corners,
                                  always_free=(0, 1), deadline=deadline)
        ids = [None, None] + ids
        order = graph.shortest_path(0, 1)
        if order is None:
            raise PlanningError(ErrorCode.NO_VALID_PATH,
                                f'goal is not reachable around the inflated obstacles '
                                f'(polygons with {k} edge(s) per quarter turn)')
        interior = order[1:-1]
        return self._result(world, problem,
                            [start] + [graph.points[m] for m in interior] + [goal],
                            [ids[m] for m in interior], int(graph.free.sum()), k)

    def _result(self, world: PlanarWorld, problem: PlanningProblem,
                pts2d: Sequence[np.ndarray], vertex_ids: list, n_nodes: int,
                k: int) -> PlanResult:
        return PlanResult(waypoints=world.lift(pts2d, problem.start, problem.goal),
                          planner_id=self.id,
                          info={'vertex_ids': [tuple(v) for v in vertex_ids],
                                'graph_nodes': n_nodes,
                                'arc_segments': k})
