"""Turn model text into waypoints, or a typed parse error; never raises.

Accepted answers, in order of preference:

1. the small model's dialect ``W o2 v5 o0 v1 G`` (needs the problem to decode the
   named obstacle corners, see :mod:`fm_planner_llm.prompt`);
2. JSON: ``{"waypoints": [[x, y, z], ...]}`` (also ``path``/``points``/``waypoint``
   keys, lists of ``{"x":, "y":, "z":}`` objects, or a bare list of points), inside
   code fences or surrounded by chatter;
3. points in prose: ``(x, y, z)`` tuples or ``[x, y, z]`` lists.

``<think>...</think>`` blocks (DeepSeek-R1 style) are dropped first; an unclosed
one means the answer was cut off (``TRUNCATED``). Points with 2 coordinates get the
altitude of the start (or ``default_z``); non-finite values, other arities and
magnitudes beyond ``max_abs`` [m] are errors, not guesses.

Bounded input: an answer longer than :data:`MAX_ANSWER_BYTES` is rejected
(``TOO_LONG``) before any parsing, and parsing runs in time linear in the answer's
length: the regular expressions cannot backtrack quadratically, and the search for a
JSON value, which tries ``json`` at each opening bracket, stops after a work budget
proportional to the length (a deeply nested or bracket-strewn answer would otherwise
cost quadratic time: 0.9 s for a 4,000-deep ``[[[...]]]``, minutes for 200 kB).
"""

from __future__ import annotations

import bisect
import enum
import json
import math
import re
from dataclasses import dataclass, field
from typing import Any, Sequence

from fm_planner_core.planning import PlanningProblem

from .tokenizer import MAX_OBSTACLES, MAX_VERTICES

#: Coordinates beyond this magnitude [m] are rejected as absurd.
DEFAULT_MAX_ABS = 1000.0
#: The limit on a model answer [bytes, UTF-8]: the parser rejects longer texts, the HTTP
#: transport (:mod:`fm_planner_llm.backends.openai_transport`) stops reading a response
#: body there. A path answer is well under 2 kB, a 4,096-token reasoning answer ~16 kB.
MAX_ANSWER_BYTES = 64 * 1024
#: JSON search budget: characters that ``json`` may scan, in total over all attempts,
#: per character of the answer, plus a floor (so short answers are never cut short).
_JSON_WORK_PER_CHAR = 16
_JSON_WORK_FLOOR = 1 << 18
#: First window of a JSON attempt [chars], and how close to a window's end an error may
#: be caused by the cut (``-Infinity``, ``\\uXXXX`` and number exponents are shorter).
_WINDOW = 128
_WINDOW_LOOKAHEAD = 16
_RECURSION_COST = 8
#: What one attempt costs beyond the characters it scans (an exception, a copy) [chars].
_ATTEMPT_COST = 64
# One way to match each number (``\d+\.?\d*`` could split a digit run in n ways: O(n^2)).
_NUM = r'[-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?|[-+]?(?:nan|NaN|inf|Infinity|infinity)'
_TUPLE = re.compile(r'[\(\[]\s*(' + _NUM + r')\s*,\s*(' + _NUM + r')\s*(?:,\s*(' + _NUM
                    + r')\s*)?(?:,\s*(' + _NUM + r')\s*)?[\)\]]')
# Possessive language tag and blank: an unclosed fence must not be rescanned per tag length.
_FENCE = re.compile(r'```[a-zA-Z0-9_-]*+\s*+(.*?)```', re.S)
_THINK_TAG = re.compile(r'<(/?)think>', re.I)
_CLOSERS = re.compile(r'[\]\}]')
_DIALECT = re.compile(r'(?:^|\s)W(?:\s+o\d+\s+v\d+)*(?:\s+G(?:\s|$)|\s*$)|(?:^|\s)W\s+o\d+')
_KEYS = ('waypoints', 'path', 'points', 'waypoint', 'trajectory')


class ParseErrorKind(str, enum.Enum):
    """Why a model answer gave no waypoints."""

    EMPTY = 'EMPTY'                  # nothing (or only whitespace / reasoning) to parse
    NO_WAYPOINTS = 'NO_WAYPOINTS'    # no point list found
    TRUNCATED = 'TRUNCATED'          # the answer stops mid-way (unclosed JSON/think/dialect)
    NON_FINITE = 'NON_FINITE'        # NaN or inf in a coordinate
    WRONG_ARITY = 'WRONG_ARITY'      # a point without 2 or 3 coordinates
    OUT_OF_RANGE = 'OUT_OF_RANGE'    # absurd magnitudes
    BAD_TOKEN = 'BAD_TOKEN'          # dialect: a word out of place
    BAD_INDEX = 'BAD_INDEX'          # dialect: obstacle/vertex index that does not exist
    TOO_LONG = 'TOO_LONG'            # longer than MAX_ANSWER_BYTES


@dataclass
class ParseResult:
    """Parsed waypoints [m] (map frame) or an error; ``format`` says what was found."""

    waypoints: list[tuple[float, float, float]] = field(default_factory=list)
    error: ParseErrorKind | None = None
    message: str = ''
    format: str = ''
    vertex_ids: list[tuple[int, int]] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return self.error is None and len(self.waypoints) >= 1


def _fail(kind: ParseErrorKind, msg: str, fmt: str = '') -> ParseResult:
    return ParseResult(error=kind, message=msg, format=fmt)


def parse_response(text: Any, problem: PlanningProblem | None = None,
                   max_abs: float = DEFAULT_MAX_ABS,
                   default_z: float | None = None) -> ParseResult:
    """Parse a model answer (JSON, dialect, or points in prose). Never raises."""
    try:
        return _parse(text, problem, max_abs, default_z)
    except Exception as exc:  # a parser bug must surface as a typed error, not a crash
        return _fail(ParseErrorKind.NO_WAYPOINTS, f'parser error: {type(exc).__name__}: {exc}')


def _too_long(text: str) -> ParseResult | None:
    """TOO_LONG when ``text`` exceeds MAX_ANSWER_BYTES in UTF-8, else None."""
    if len(text) > MAX_ANSWER_BYTES or (
            len(text) * 4 > MAX_ANSWER_BYTES
            and len(text.encode('utf-8', 'surrogatepass')) > MAX_ANSWER_BYTES):
        return _fail(ParseErrorKind.TOO_LONG, f'the answer has more than {MAX_ANSWER_BYTES} '
                     f'bytes (MAX_ANSWER_BYTES): not parsed')
    return None


def _drop_reasoning(text: str) -> tuple[str, bool]:
    """``text`` without its complete ``<think>...</think>`` blocks (each becomes a space);
    True when an unclosed ``<think>`` was found (the text is cut there).

    One scan over the tags (a lazy ``<think>.*?</think>`` regex rescans the rest of the
    text for every unclosed ``<think>``: quadratic).
    """
    out: list[str] = []
    pos = 0
    open_at = None
    for m in _THINK_TAG.finditer(text):
        closing = bool(m.group(1))
        if open_at is None:
            if not closing:
                open_at = m.start()
        elif closing:
            out += [text[pos:open_at], ' ']
            pos, open_at = m.end(), None
    if open_at is not None:
        out.append(text[pos:open_at])
        return ''.join(out), True
    out.append(text[pos:])
    return ''.join(out), False


class _Budget:
    """Characters the JSON search may still scan (see ``_JSON_WORK_PER_CHAR``)."""

    def __init__(self, n: int):
        self.left = _JSON_WORK_PER_CHAR * n + _JSON_WORK_FLOOR
        self.exhausted = False

    def spend(self, n: int) -> bool:
        """Charge ``n``; False (and ``exhausted``) once nothing is left."""
        self.left -= max(1, n)
        if self.left < 0:
            self.exhausted = True
        return not self.exhausted


def _parse(text, problem, max_abs, default_z) -> ParseResult:
    if not isinstance(text, str):
        return _fail(ParseErrorKind.EMPTY, f'expected text, got {type(text).__name__}')
    too_long = _too_long(text)
    if too_long is not None:
        return too_long
    body, unclosed = _drop_reasoning(text)
    if unclosed:
        if not body.strip():
            return _fail(ParseErrorKind.TRUNCATED, 'the reasoning block never ends (<think> '
                         'without </think>)')
    body = body.replace('</think>', ' ')
    if not body.strip():
        return _fail(ParseErrorKind.EMPTY, 'the answer is empty')
    if default_z is None and problem is not None:
        default_z = float(problem.start[2])

    if problem is not None and _DIALECT.search(body) and not re.search(r'[\[\{\(]', body):
        return parse_dialect(body, problem)

    fences = _FENCE.findall(body)
    candidates = fences + [body]
    saw_json_start = False
    budget = _Budget(len(body))
    for cand in candidates:
        pts, started = _json_points(cand, budget)
        saw_json_start = saw_json_start or started
        if pts is not None:
            return _validate(pts, 'json', max_abs, default_z)
    # Unterminated fence: ``` without a closing one.
    if body.count('```') % 2 == 1:
        tail = body[body.rfind('```') + 3:]
        pts, _ = _json_points(tail, budget)
        if pts is not None:
            return _validate(pts, 'json', max_abs, default_z)
        return _fail(ParseErrorKind.TRUNCATED, 'code fence is never closed', 'json')
    if saw_json_start and _looks_truncated(body):
        return _fail(ParseErrorKind.TRUNCATED, 'the JSON answer stops before it is complete',
                     'json')
    tuples = [[g for g in m.groups() if g is not None] for m in _TUPLE.finditer(body)]
    if tuples:
        pts = [[_to_float(v) for v in t] for t in tuples]
        return _validate(pts, 'tuples', max_abs, default_z)
    if problem is not None and re.search(r'(?:^|\s)W(?:\s|$)', body):
        return parse_dialect(body, problem)
    if saw_json_start:
        return _fail(ParseErrorKind.NO_WAYPOINTS, 'JSON found but no point list in it'
                     + (' (search stopped: too many brackets)' if budget.exhausted else ''),
                     'json')
    return _fail(ParseErrorKind.NO_WAYPOINTS, 'no waypoints found in the answer')


def _looks_truncated(body: str) -> bool:
    s = body.rstrip()
    opens = s.count('[') + s.count('{')
    closes = s.count(']') + s.count('}')
    return opens > closes


def _to_float(v: Any) -> float:
    if isinstance(v, bool):
        raise TypeError('booleans are not coordinates')
    if isinstance(v, (int, float)):
        return float(v)
    if isinstance(v, str):
        s = v.strip().lower()
        if s in ('nan', '+nan', '-nan'):
            return math.nan
        if s in ('inf', '+inf', 'infinity', '+infinity'):
            return math.inf
        if s in ('-inf', '-infinity'):
            return -math.inf
        return float(s)
    raise TypeError(f'{type(v).__name__} is not a coordinate')


def _as_points(obj: Any) -> list | None:
    """A list of coordinate lists from a decoded JSON value, or None when it is not one."""
    if isinstance(obj, dict):
        for key in _KEYS:
            for k, v in obj.items():
                if isinstance(k, str) and k.lower() == key:
                    return _as_points(v)
        for v in obj.values():  # e.g. {"answer": {"waypoints": ...}}
            if isinstance(v, (dict, list)):
                pts = _as_points(v)
                if pts is not None:
                    return pts
        return None
    if isinstance(obj, list) and obj:
        out = []
        for p in obj:
            if isinstance(p, dict) and any(k in p for k in ('x', 'y')):
                out.append([p.get(k) for k in ('x', 'y', 'z') if k in p])
            elif isinstance(p, (list, tuple)) and all(
                    isinstance(v, (int, float, str)) and not isinstance(v, bool) for v in p):
                out.append(list(p))
            else:
                return None
        return out
    return None


def _json_points(text: str, budget: _Budget) -> tuple[list | None, bool]:
    """First JSON value in ``text`` that holds points; (points or None, saw '{'/'[' start).

    ``json`` is tried at each opening bracket, then a lenient variant
    (:func:`_try_relaxed`); what they scan is charged to ``budget`` and the search gives
    up when it is spent, so a text of nested or unclosed brackets costs linear time
    (what an attempt scans is about what it needs, see :func:`_decode_at`).
    """
    dec = json.JSONDecoder()
    started = False
    n = len(text)
    ticks = [m.start() for m in re.finditer('`', text)]
    closers = [m.start() for m in _CLOSERS.finditer(text)]
    relaxed = None
    i = 0
    for m in re.finditer(r'[\[\{]', text):
        j = m.start()
        if j < i:
            continue
        started = True
        if budget.exhausted:
            break
        obj, end = _decode_at(dec, text, j, budget)
        if end is None:
            if relaxed is None:
                relaxed = _relaxed(text)
            obj = _try_relaxed(text, relaxed, j, ticks, closers, budget)
            if obj is None:
                continue
            end = n
        try:
            pts = _as_points(obj)
        except RecursionError:
            pts = None
        if pts is not None:
            return pts, started
        i = max(end, j + 1)
    return None, started


def _decode_at(dec: json.JSONDecoder, text: str, j: int, budget: _Budget
               ) -> tuple[Any, int | None]:
    """``dec.raw_decode(text, j)`` as (value, end), or (None, None) when it fails.

    Decoded in growing windows ``text[j:j + w]``: a failure costs time in proportion to
    the window, not to ``j`` (a JSONDecodeError counts the lines before its position,
    which made trying every bracket of a long text quadratic). A window's verdict is
    final unless the parser may have run into the window's end: an error within
    ``_WINDOW_LOOKAHEAD`` characters of it, or an unterminated string.
    """
    n = len(text)
    w = _WINDOW
    while True:
        stop = min(n, j + w)
        window = text[j:stop]
        if budget.exhausted:
            return None, None
        try:
            obj, e = dec.raw_decode(window)
            budget.spend(_ATTEMPT_COST + e)
            return obj, j + e
        except json.JSONDecodeError as exc:
            cut = (exc.pos >= len(window) - _WINDOW_LOOKAHEAD
                   or exc.msg.startswith('Unterminated string'))
            budget.spend(_ATTEMPT_COST + (len(window) if cut else exc.pos))
        except RecursionError:      # nesting within the window: too deep in any window
            budget.spend(_RECURSION_COST * len(window))   # ~1,000 frames: dearer than a scan
            return None, None
        except ValueError:          # an integer too long to convert, maybe cut short
            budget.spend(_ATTEMPT_COST + len(window))
            cut = True
        if not cut or stop == n:
            return None, None
        w *= 4


def _relaxed(text: str) -> str:
    """``text`` made JSON-like where a model wrote Python: single quotes, tuples, trailing
    commas. Position-preserving (the comma becomes a space), so an offset in ``text`` is
    the same offset here."""
    t = text.replace("'", '"').replace('(', '[').replace(')', ']')
    return re.sub(r',(\s*+[\]\}])', r' \1', t)


def _try_relaxed(text: str, relaxed: str, j: int, ticks: list[int], closers: list[int],
                 budget: _Budget) -> Any:
    """The lenient second attempt at ``text[j]``: a value of ``relaxed`` (see
    :func:`_relaxed`) that starts at ``j`` and ends exactly at the last closing bracket
    before the next backtick (``ticks`` and ``closers``: sorted positions of both in
    ``text``), else None."""
    stop = ticks[bisect.bisect_right(ticks, j)] if ticks and ticks[-1] > j else len(text)
    k = bisect.bisect_left(closers, stop) - 1
    if k < 0 or closers[k] <= j:
        return None
    obj, end = _decode_at(json.JSONDecoder(), relaxed, j, budget)
    return obj if end == closers[k] + 1 else None


def _validate(pts: list, fmt: str, max_abs: float, default_z: float | None) -> ParseResult:
    if not pts:
        return _fail(ParseErrorKind.NO_WAYPOINTS, 'the point list is empty', fmt)
    out = []
    for k, p in enumerate(pts):
        try:
            vals = [_to_float(v) for v in p]
        except (TypeError, ValueError) as exc:
            return _fail(ParseErrorKind.NO_WAYPOINTS, f'point {k}: {exc}', fmt)
        if len(vals) == 2:
            vals.append(0.0 if default_z is None else default_z)
        if len(vals) != 3:
            return _fail(ParseErrorKind.WRONG_ARITY,
                         f'point {k} has {len(vals)} coordinates, expected 3', fmt)
        if not all(math.isfinite(v) for v in vals):
            return _fail(ParseErrorKind.NON_FINITE, f'point {k} is not finite: {vals}', fmt)
        if any(abs(v) > max_abs for v in vals):
            return _fail(ParseErrorKind.OUT_OF_RANGE,
                         f'point {k} {vals} exceeds {max_abs:g} m', fmt)
        out.append(tuple(vals))
    return ParseResult(waypoints=out, format=fmt)


def parse_dialect(text: str, problem: PlanningProblem) -> ParseResult:
    """Decode ``W o<i> v<j> ... G`` against ``problem``; start and goal included."""
    from fm_planner_core.corner_graph import EPSILON, inflated_vertices

    from .prompt import dialect_frame
    if not isinstance(text, str):
        return _fail(ParseErrorKind.EMPTY, 'expected text', 'dialect')
    too_long = _too_long(text)
    if too_long is not None:
        return too_long
    words = text.split()
    if 'W' not in words:
        return _fail(ParseErrorKind.NO_WAYPOINTS, 'no W (waypoints) marker', 'dialect')
    words = words[words.index('W') + 1:]
    frame = dialect_frame(problem)
    n_obs = len(frame.problem.obstacles)
    ids: list[tuple[int, int]] = []
    k = 0
    done = False
    while k < len(words):
        w = words[k]
        if w == 'G':
            done = True
            break
        m = re.fullmatch(r'o(\d+)', w)
        if not m:
            return _fail(ParseErrorKind.BAD_TOKEN, f'expected o<i> or G, got {w!r}', 'dialect')
        if k + 1 >= len(words):
            break
        mv = re.fullmatch(r'v(\d+)', words[k + 1])
        if not mv:
            return _fail(ParseErrorKind.BAD_TOKEN,
                         f'expected v<j> after {w}, got {words[k + 1]!r}', 'dialect')
        # (a digit run longer than any index is not converted: int() of it is costly)
        i, j = (int(g) if len(g) < 7 else 10 ** 7 for g in (m.group(1), mv.group(1)))
        if i >= min(n_obs, MAX_OBSTACLES):
            return _fail(ParseErrorKind.BAD_INDEX,
                         f'obstacle {w[:12]} does not exist ({n_obs} obstacles)', 'dialect')
        if j >= MAX_VERTICES:
            return _fail(ParseErrorKind.BAD_INDEX,
                         f'vertex {words[k + 1][:12]} does not exist '
                         f'(v0..v{MAX_VERTICES - 1})', 'dialect')
        ids.append((i, j))
        k += 2
    if not done:
        return _fail(ParseErrorKind.TRUNCATED, 'the answer ends before G', 'dialect')
    p = frame.problem
    xy = [tuple(p.start[:2])]
    for i, j in ids:
        xy.append(inflated_vertices(p.obstacles[i], p.clearance + EPSILON, 1, p.mode)[j])
    xy.append(tuple(p.goal[:2]))
    pts = _lift(xy, p.start[2], p.goal[2])
    pts = [frame.to_original(q) for q in pts]
    pts[0], pts[-1] = tuple(problem.start), tuple(problem.goal)
    orig_ids = [(frame.order[i], j) for i, j in ids]
    return ParseResult(waypoints=pts, format='dialect', vertex_ids=orig_ids)


def _lift(xy: Sequence[Sequence[float]], z0: float, z1: float) -> list[tuple[float, float, float]]:
    """Planar points to 3D, z linear in planar arc length (as the visibility planner does)."""
    seg = [math.dist(a, b) for a, b in zip(xy[:-1], xy[1:])]
    total = sum(seg)
    out = []
    acc = 0.0
    for k, (x, y) in enumerate(xy):
        f = (acc / total) if total > 0 else (k / max(1, len(xy) - 1))
        out.append((float(x), float(y), float(z0 + (z1 - z0) * f)))
        if k < len(seg):
            acc += seg[k]
    return out
