"""Bird's-eye map image of a planning problem, as the paper's VLM input figure.

The paper fed VLMs annotated top-down maps: obstacles, the start in blue, the goal
in red, with axes so that coordinates can be read off. :func:`render_map` draws
that with matplotlib's Agg backend (no display needed) at a fixed pixel size, and
returns the PNG together with the exact world→pixel transform it was drawn with,
so tests (and overlays) can check where things are.

Conventions: x to the right, y up (ENU map frame seen from above), 1 m grid,
ticks labelled in metres; z is ignored (obstacles are drawn as their x/y
footprint).
"""

from __future__ import annotations

import base64
import io
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from fm_planner_core.geometry import Bounds, Box
from fm_planner_core.planning import PlanningProblem

#: RGB colours [0, 255] used in the image (tests look for them).
START_RGB = (0, 0, 255)
GOAL_RGB = (255, 0, 0)
OBSTACLE_RGB = (90, 90, 90)
BACKGROUND_RGB = (255, 255, 255)
PATH_RGB = (0, 160, 0)


@dataclass(frozen=True)
class RenderedMap:
    """A rendered map: PNG bytes plus the transform between world [m] and pixels.

    Pixel coordinates are (column, row) with row 0 at the top of the image.
    """

    png: bytes
    width: int
    height: int
    #: column = a_x * x + b_x, row = a_y * y + b_y (a_y < 0: y grows upwards)
    a_x: float
    b_x: float
    a_y: float
    b_y: float

    def world_to_pixel(self, x: float, y: float) -> tuple[float, float]:
        """(column, row) [px] of the world point (x, y) [m]."""
        return self.a_x * x + self.b_x, self.a_y * y + self.b_y

    def pixel_to_world(self, col: float, row: float) -> tuple[float, float]:
        """World (x, y) [m] of pixel (column, row)."""
        return (col - self.b_x) / self.a_x, (row - self.b_y) / self.a_y

    @property
    def metres_per_pixel(self) -> float:
        return 1.0 / abs(self.a_x)

    def data_url(self) -> str:
        """``data:image/png;base64,...`` as OpenAI-compatible servers accept it."""
        return 'data:image/png;base64,' + base64.b64encode(self.png).decode('ascii')

    def rgb(self) -> np.ndarray:
        """Decoded image, (height, width, 3) uint8."""
        import matplotlib.image as mpimg
        img = mpimg.imread(io.BytesIO(self.png), format='png')
        if img.dtype != np.uint8:
            img = np.clip(np.rint(img * 255.0), 0, 255).astype(np.uint8)
        return img[..., :3]


def render_map(problem: PlanningProblem | None = None, *,
               start: Sequence[float] | None = None,
               goal: Sequence[float] | None = None,
               obstacles: Sequence[Box] = (),
               bounds: Bounds | None = None,
               height_px: int = 1000,
               grid_step: float = 1.0,
               marker_radius: float = 0.25,
               label_points: bool = True,
               label_obstacles: bool = False,
               path: Sequence[Sequence[float]] | None = None,
               title: str | None = None) -> RenderedMap:
    """Draw the bird's-eye map of ``problem`` (or of the given parts).

    Args:
        problem: supplies start, goal, obstacles and bounds (keywords override).
        height_px: image height [px]; the width follows the workspace aspect ratio.
        grid_step: grid and tick spacing [m].
        marker_radius: radius of the start/goal discs [m].
        label_points: write "start (x, y)" / "goal (x, y)" next to the discs.
        label_obstacles: write each obstacle's id just above it.
        path: optional path to overlay (for figures; not sent to the VLM).
        title: optional title line.
    """
    import matplotlib
    matplotlib.use('Agg', force=False)
    from matplotlib.figure import Figure
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.patches import Circle, Rectangle

    if problem is not None:
        start = problem.start if start is None else start
        goal = problem.goal if goal is None else goal
        obstacles = obstacles or problem.obstacles
        bounds = bounds or problem.bounds
    bounds = bounds or Bounds()
    if start is None or goal is None:
        raise ValueError('render_map needs a start and a goal (or a problem)')
    if not (100 <= int(height_px) <= 4096):
        raise ValueError(f'height_px must be in [100, 4096], got {height_px}')
    (x0, x1), (y0, y1) = _xy_limits(bounds)

    dpi = 100.0
    # Margins [in] leave room for tick labels and axis titles.
    left, right, bottom, top = 0.75, 0.25, 0.6, 0.5 if title else 0.3
    plot_h = height_px / dpi - bottom - top
    plot_w = plot_h * (x1 - x0) / (y1 - y0)
    fig_w, fig_h = plot_w + left + right, height_px / dpi
    fig = Figure(figsize=(fig_w, fig_h), dpi=dpi, facecolor='white')
    canvas = FigureCanvasAgg(fig)
    ax = fig.add_axes((left / fig_w, bottom / fig_h, plot_w / fig_w, plot_h / fig_h))
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect('equal', adjustable='box')
    ax.set_facecolor('white')
    ticks_x = np.arange(np.ceil(x0 / grid_step) * grid_step, x1 + 1e-9, grid_step)
    ticks_y = np.arange(np.ceil(y0 / grid_step) * grid_step, y1 + 1e-9, grid_step)
    ax.set_xticks(ticks_x)
    ax.set_yticks(ticks_y)
    ax.tick_params(labelsize=8)
    ax.grid(True, color=(0.82, 0.82, 0.82), linewidth=0.6)
    ax.set_axisbelow(True)
    ax.set_xlabel('x [m]')
    ax.set_ylabel('y [m]')
    if title:
        ax.set_title(title, fontsize=9)

    obstacle_rgb = tuple(c / 255.0 for c in OBSTACLE_RGB)
    for box in obstacles:
        lo, hi = box.lo, box.hi
        ax.add_patch(Rectangle((lo[0], lo[1]), hi[0] - lo[0], hi[1] - lo[1],
                               facecolor=obstacle_rgb, edgecolor='black', linewidth=1.0,
                               zorder=2))
        if label_obstacles and box.id:
            ax.text(box.center[0], hi[1] + 0.08, box.id, ha='center', va='bottom',
                    fontsize=7, zorder=4)
    if path is not None and len(path) >= 2:
        p = np.asarray(path, dtype=float)
        ax.plot(p[:, 0], p[:, 1], color=tuple(c / 255.0 for c in PATH_RGB), linewidth=1.5,
                zorder=3)
    for point, rgb, name in ((start, START_RGB, 'start'), (goal, GOAL_RGB, 'goal')):
        colour = tuple(c / 255.0 for c in rgb)
        ax.add_patch(Circle((float(point[0]), float(point[1])), marker_radius,
                            facecolor=colour, edgecolor=colour, zorder=5))
        if label_points:
            # Label beside the disc, on the side with room, never over it.
            dx = marker_radius + 0.12
            ha = 'left'
            if float(point[0]) + dx + 1.6 > x1:
                dx, ha = -dx, 'right'
            ax.text(float(point[0]) + dx, float(point[1]),
                    f'{name} ({float(point[0]):.1f}, {float(point[1]):.1f})',
                    color=colour, fontsize=8, ha=ha, va='center', zorder=6,
                    bbox=dict(facecolor='white', edgecolor='none', alpha=0.8, pad=0.5))

    canvas.draw()
    width, height = canvas.get_width_height()
    # Affine data->display transform; display y points up from the bottom.
    (c0, r0), (c1, r1) = ax.transData.transform([(x0, y0), (x1, y1)])
    a_x = (c1 - c0) / (x1 - x0)
    b_x = c0 - a_x * x0
    a_yd = (r1 - r0) / (y1 - y0)
    b_yd = r0 - a_yd * y0
    buf = io.BytesIO()
    fig.savefig(buf, format='png', dpi=dpi, facecolor='white')
    return RenderedMap(png=buf.getvalue(), width=width, height=height,
                       a_x=a_x, b_x=b_x, a_y=-a_yd, b_y=height - b_yd)


def _xy_limits(bounds: Bounds) -> tuple[tuple[float, float], tuple[float, float]]:
    return (float(bounds.xmin), float(bounds.xmax)), (float(bounds.ymin), float(bounds.ymax))


def main(argv=None) -> int:
    """``python -m fm_planner_llm.map_render s1 --out s1.png``: the VLM's view of a scenario."""
    import argparse
    from fm_planner_core.scenarios import load_scenario
    ap = argparse.ArgumentParser(description=main.__doc__)
    ap.add_argument('scenario', help="scenario name ('s1', 's2', ...) or YAML file")
    ap.add_argument('--out', required=True, help='PNG file to write')
    ap.add_argument('--height', type=int, default=1000, help='image height [px]')
    ap.add_argument('--labels', action='store_true', help='write obstacle ids')
    args = ap.parse_args(argv)
    m = render_map(load_scenario(args.scenario).problem(), height_px=args.height,
                   label_obstacles=args.labels, title=args.scenario)
    with open(args.out, 'wb') as f:
        f.write(m.png)
    print(f'wrote {args.out} ({m.width}x{m.height} px, {m.metres_per_pixel * 100:.2f} cm/px)')
    return 0


if __name__ == '__main__':
    import sys
    sys.exit(main())
