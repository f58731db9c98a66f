"""The paper's flight metrics: SR, ACT, PL and ESS = SR / ACT."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np


@dataclass(frozen=True)
class Trial:
    """One flight (or one planning query judged as a flight).

    Attributes:
        success: reached the goal without collision.
        completion_time: time from takeoff to arrival [s] (ignored on failure).
        path_length: flown or planned path length [m] (ignored on failure).
    """

    success: bool
    completion_time: float = math.nan
    path_length: float = math.nan


@dataclass(frozen=True)
class Summary:
    """Aggregates over trials.

    ``sr`` is a fraction in [0, 1]; ``act`` [s] and ``pl`` [m] average the successful
    trials only (NaN when none succeeded); ``ess`` follows the paper's units,
    SR in percent divided by ACT in seconds (%/s), and is 0 without a success.
    """

    n: int
    sr: float
    act: float
    pl: float
    ess: float

    def row(self) -> dict:
        return {'n': self.n, 'SR': self.sr, 'ACT': self.act, 'PL': self.pl, 'ESS': self.ess}


def success_rate(trials: Sequence[Trial]) -> float:
    return sum(t.success for t in trials) / len(trials) if trials else 0.0


def ess(sr: float, act: float) -> float:
    """Efficiency-success score: SR [%] / ACT [s]; 0 when nothing succeeded."""
    if sr <= 0.0 or not math.isfinite(act) or act <= 0.0:
        return 0.0
    return 100.0 * sr / act


def summarize(trials: Iterable[Trial]) -> Summary:
    trials = list(trials)
    ok = [t for t in trials if t.success]
    sr = success_rate(trials)
    act = float(np.mean([t.completion_time for t in ok])) if ok else math.nan
    pl = float(np.mean([t.path_length for t in ok])) if ok else math.nan
    return Summary(len(trials), sr, act, pl, ess(sr, act))


def percentile(values: Sequence[float], q: float) -> float:
    """``q``-th percentile (0-100) of finite values; NaN for none."""
    v = [x for x in values if math.isfinite(x)]
    return float(np.percentile(v, q)) if v else math.nan
