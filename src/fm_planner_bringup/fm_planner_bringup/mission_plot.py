"""Trajectory plot of one mission: flown path, planned paths, detected vs true obstacles."""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

from fm_planner_core.geometry import Bounds, Box


def plot_mission(path: str | Path, bounds: Bounds, true_obstacles: Sequence[Box],
                 detected: Sequence[Box], planned: Sequence[Sequence[Sequence[float]]],
                 flown: Sequence[Sequence[float]], start, goal, clearance: float,
                 title: str = '') -> Path:
    """Write a top-down PNG of a mission and return its path.

    Args:
        planned: every planned path received (the last one drawn boldest) [m].
        flown: flown vehicle positions (ground truth) [m].
        clearance: surface clearance drawn as a shaded band around true obstacles [m].
    """
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    from matplotlib.patches import FancyBboxPatch, Rectangle

    fig, ax = plt.subplots(figsize=(5.2, 10.0))
    ax.add_patch(Rectangle((bounds.xmin, bounds.ymin), bounds.xmax - bounds.xmin,
                           bounds.ymax - bounds.ymin, fill=False, lw=1.0, color='k'))
    for o in true_obstacles:
        (x0, y0, _), (sx, sy, _) = o.lo, o.size
        ax.add_patch(FancyBboxPatch((x0, y0), sx, sy,
                                    boxstyle=f'round,pad={clearance}', fc='0.9',
                                    ec='none', zorder=1))
        ax.add_patch(Rectangle((x0, y0), sx, sy, fc='0.45', ec='k', zorder=2,
                               label='true obstacle' if o is true_obstacles[0] else None))
    for i, o in enumerate(detected):
        (x0, y0, _), (sx, sy, _) = o.lo, o.size
        ax.add_patch(Rectangle((x0, y0), sx, sy, fill=False, ec='tab:orange', lw=1.6,
                               ls='--', zorder=3, label='detected' if i == 0 else None))
    for i, p in enumerate(planned):
        if len(p) < 2:
            continue
        last = i == len(planned) - 1
        ax.plot([q[0] for q in p], [q[1] for q in p], color='tab:green',
                lw=1.8 if last else 0.8, alpha=1.0 if last else 0.4, zorder=4,
                label='planned (final)' if last else ('planned (earlier)' if i == 0 else None))
    if len(flown) >= 2:
        ax.plot([q[0] for q in flown], [q[1] for q in flown], color='tab:purple', lw=1.4,
                zorder=5, label='flown')
    ax.plot(start[0], start[1], 'o', color='tab:blue', ms=9, zorder=6, label='start')
    ax.plot(goal[0], goal[1], '*', color='tab:red', ms=13, zorder=6, label='goal')
    ax.set_aspect('equal')
    ax.set_xlim(bounds.xmin - 0.5, bounds.xmax + 0.5)
    ax.set_ylim(bounds.ymin - 0.5, bounds.ymax + 0.5)
    ax.set_xlabel('x (east) [m]')
    ax.set_ylabel('y (north) [m]')
    ax.grid(True, lw=0.3)
    ax.legend(loc='upper right', fontsize=7)
    if title:
        ax.set_title(title, fontsize=9)
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def plot_speed_bound(path: str | Path, samples: Sequence[tuple[float, float, str]],
                     title: str = '') -> Path:
    """Plot the executor's safety speed bound over time and shade its holds.

    Args:
        samples: (time [s], ``ExecutorState.speed_bound`` [m/s] (NaN: not following),
            ``hold_reason`` ('' when not holding for want of a safe path)).
    """
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    t0 = samples[0][0]
    t = [s[0] - t0 for s in samples]
    fig, ax = plt.subplots(figsize=(8.0, 3.0))
    ax.plot(t, [s[1] for s in samples], lw=1.2, color='tab:blue', label='speed bound')
    start = None
    for ti, s in zip(t, samples):
        if s[2] and start is None:
            start = ti
        elif not s[2] and start is not None:
            ax.axvspan(start, ti, color='tab:red', alpha=0.15)
            start = None
    if start is not None:
        ax.axvspan(start, t[-1], color='tab:red', alpha=0.15, label='hold (no safe path)')
    ax.set_xlabel('time [s]')
    ax.set_ylabel('speed bound [m/s]')
    ax.set_ylim(bottom=0.0)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
