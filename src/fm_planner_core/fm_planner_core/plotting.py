"""Bird's-eye plots of planning problems and paths (matplotlib, headless).

Obstacles are drawn as their footprints with the clearance zone shaded (the exact
rounded rectangle in surface mode, a disc in centre mode), start in blue, goal in red,
one coloured polyline per planner.
"""

from __future__ import annotations

import os
from typing import Mapping, Sequence

import matplotlib

matplotlib.use('Agg')  # headless: benchmarks run without a display
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle, FancyBboxPatch, Rectangle  # noqa: E402

from .planning import PlanningProblem  # noqa: E402

#: Fixed colours per planner id so plots of different scenarios compare at a glance.
PLANNER_COLOURS = {
    'visibility': 'black', 'astar': 'tab:green', 'astar8': 'tab:olive',
    'rrt': 'tab:orange', 'greedy': 'tab:purple', 'llm_local': 'tab:cyan',
    'llm_openai': 'tab:pink', 'vlm_openai': 'tab:brown',
}


def draw_problem(ax, problem: PlanningProblem) -> None:
    """Draw bounds, obstacles with their clearance zones, start and goal on ``ax``."""
    b = problem.bounds
    ax.add_patch(Rectangle((b.xmin, b.ymin), b.xmax - b.xmin, b.ymax - b.ymin,
                           fill=False, lw=1.0, ec='0.3'))
    c = problem.clearance
    for box in problem.obstacles:
        (x0, y0, _), (x1, y1, _) = box.lo, box.hi
        if problem.mode == 'center':
            ax.add_patch(Circle(box.center[:2], c, fc='tab:red', alpha=0.12, ec='none'))
        elif c > 0:
            ax.add_patch(FancyBboxPatch((x0, y0), x1 - x0, y1 - y0,
                                        boxstyle=f'round,pad={c},rounding_size={c}',
                                        fc='tab:red', alpha=0.12, ec='none'))
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fc='0.45', ec='0.1', lw=0.8))
        if box.id:
            ax.text(box.center[0], box.center[1], box.id, ha='center', va='center',
                    fontsize=7, color='white')
    ax.plot(*problem.start[:2], 'o', color='tab:blue', ms=9, label='start', zorder=5)
    ax.plot(*problem.goal[:2], 'o', color='tab:red', ms=9, label='goal', zorder=5)
    ax.set_xlim(b.xmin - 0.3, b.xmax + 0.3)
    ax.set_ylim(b.ymin - 0.3, b.ymax + 0.3)
    ax.set_aspect('equal')
    ax.set_xlabel('x [m] (east)')
    ax.set_ylabel('y [m] (north)')
    ax.grid(True, lw=0.3, alpha=0.5)


def plot_paths(problem: PlanningProblem, paths: Mapping[str, Sequence[Sequence[float]]],
               out_png: str | os.PathLike, title: str = '',
               lengths: Mapping[str, float] | None = None) -> str:
    """Write a PNG of ``problem`` with one polyline per entry of ``paths``; returns the path.

    Args:
        paths: label -> polyline (x, y, z) [m]; empty polylines are listed as failed.
        lengths: optional label -> length [m] shown in the legend.
    """
    fig, ax = plt.subplots(figsize=(4.8, 9.0), dpi=110)
    try:
        draw_problem(ax, problem)
        for i, (label, path) in enumerate(paths.items()):
            base = label.split('#')[0].split(' ')[0]
            colour = PLANNER_COLOURS.get(base, f'C{i % 10}')
            text = label
            if lengths and label in lengths:
                text = f'{label} ({lengths[label]:.2f} m)'
            if len(path) >= 2:
                xs = [p[0] for p in path]
                ys = [p[1] for p in path]
                ax.plot(xs, ys, '-', color=colour, lw=2.2 if base == 'visibility' else 1.4,
                        alpha=0.9, label=text, zorder=4 if base == 'visibility' else 3)
            else:
                ax.plot([], [], '-', color=colour, label=f'{label} (failed)')
        ax.legend(loc='upper left', fontsize=7, framealpha=0.85)
        if title:
            ax.set_title(title, fontsize=9)
        fig.tight_layout()
        os.makedirs(os.path.dirname(os.path.abspath(out_png)), exist_ok=True)
        fig.savefig(out_png)
    finally:
        plt.close(fig)
    return str(out_png)
