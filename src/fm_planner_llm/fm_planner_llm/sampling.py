"""Self-consistency: parse, check and refine n sampled answers; keep the shortest valid one.

:func:`select` is backend-independent: it takes the answer texts (from a local model,
an HTTP server, anything) and the problem. Each sample is parsed
(:func:`~fm_planner_llm.parser.parse_response`), checked as the model wrote it
(``raw_valid``), and refined (:func:`~fm_planner_llm.refine.refine`). The winner is
the shortest raw-valid sample if there is one, else the shortest repaired one.
Drawing the samples within the deadline is the backends' job.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Sequence

from fm_planner_core.planning import PlanningError, PlanningProblem

from .parser import ParseResult, parse_response
from .refine import RefineResult, raw_valid, refine


@dataclass
class Sample:
    """One model answer and what became of it."""

    text: str
    parsed: ParseResult
    raw_valid: bool = False
    refined: RefineResult | None = None
    error: str = ''

    @property
    def valid(self) -> bool:
        return self.refined is not None


@dataclass
class Selection:
    """The samples of one query and the chosen one (``best`` is None when none is valid)."""

    samples: list[Sample] = field(default_factory=list)
    best: Sample | None = None

    @property
    def valid_samples(self) -> int:
        return sum(s.valid for s in self.samples)

    @property
    def raw_valid_samples(self) -> int:
        return sum(s.raw_valid for s in self.samples)

    def raw_output(self) -> str:
        """The chosen sample's text, or every sample's text when none was valid."""
        if self.best is not None:
            return self.best.text
        return '\n---\n'.join(s.text for s in self.samples)

    def failure(self) -> str:
        reasons = [s.parsed.message if not s.parsed.ok else s.error for s in self.samples]
        return '; '.join(dict.fromkeys(r for r in reasons if r)) or 'no samples'


def evaluate_sample(problem: PlanningProblem, text: str, checker=None,
                    parse: Callable[[str], ParseResult] | None = None,
                    repair: bool = True) -> Sample:
    """Parse, check and (if ``repair``, or when raw-valid) refine one answer; never raises."""
    checker = checker or problem.checker()
    parsed = parse(text) if parse else parse_response(text, problem)
    s = Sample(text=text, parsed=parsed)
    if not parsed.ok:
        s.error = parsed.message
        return s
    s.raw_valid = raw_valid(problem, parsed.waypoints, checker)
    if s.raw_valid or repair:
        _refine(problem, s, checker)
    return s


def _refine(problem: PlanningProblem, s: Sample, checker) -> None:
    try:
        s.refined = refine(problem, s.parsed.waypoints, checker)
    except PlanningError as exc:
        s.error = exc.message


def select(problem: PlanningProblem, texts: Sequence[str], checker=None,
           parse: Callable[[str], ParseResult] | None = None) -> Selection:
    """Evaluate every answer; the best is the shortest raw-valid, else shortest repaired.

    Identical texts are evaluated once. Repair (the expensive part) runs only when no
    sample is raw-valid, since a raw-valid one would win anyway; the others then keep
    ``refined = None`` with the reason in ``error``.
    """
    checker = checker or problem.checker()
    seen: dict[str, Sample] = {}
    samples = []
    for t in texts:
        if t not in seen:
            seen[t] = evaluate_sample(problem, t, checker, parse, repair=False)
        samples.append(seen[t])
    if not any(s.raw_valid and s.valid for s in seen.values()):
        for s in seen.values():
            if s.parsed.ok and s.refined is None:
                _refine(problem, s, checker)
    else:
        for s in seen.values():
            if s.parsed.ok and not s.raw_valid:
                s.error = 'not repaired: a raw-valid sample exists'
    sel = Selection(samples)
    valid = [s for s in seen.values() if s.valid]
    if valid:
        pool = [s for s in valid if s.raw_valid] or valid
        sel.best = min(pool, key=lambda s: s.refined.length)
    return sel



def dialect_result(planner_id: str, problem: PlanningProblem, texts: Sequence[str],
                   sel: Selection, decoding: str, t0: float, **extra):
    """The :class:`~fm_planner_core.planning.PlanResult` of a selection (or the
    NO_VALID_PATH error), with the attribution ``info`` every answer-drawing backend
    gives: samples, raw-valid counts, greedy (first) sample's raw validity, decoding,
    repaired, chosen; ``t0``: :func:`time.monotonic` at the start of the query [s]."""
    import time

    from fm_planner_core.planning import ErrorCode, PlanResult
    info = {'samples': len(sel.samples), 'valid_samples': sel.valid_samples,
            'raw_valid_samples': sel.raw_valid_samples,
            'raw_valid': bool(sel.best is not None and sel.best.raw_valid),
            'greedy_raw_valid': bool(sel.samples and sel.samples[0].raw_valid),
            'latency': time.monotonic() - t0, 'texts': list(texts), 'decoding': decoding,
            **extra}
    if sel.best is None:
        raise PlanningError(ErrorCode.NO_VALID_PATH,
                            f'no valid path among {len(texts)} samples: {sel.failure()}',
                            sel.raw_output())
    best = sel.best
    info['repaired'] = best.refined.repaired
    info['repairs'] = best.refined.actions
    info['chosen'] = sel.samples.index(best)
    info['refined_waypoints'] = list(best.refined.waypoints)
    return PlanResult(path=best.refined.waypoints, waypoints=best.parsed.waypoints,
                      planner_id=planner_id, raw_output=best.text, info=info)
