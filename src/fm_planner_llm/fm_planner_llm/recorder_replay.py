"""Record model calls as JSONL, and answer later calls from such a file.

Each line of a record file is one *logical* call of an endpoint (all retries
included)::

    {"v": 1, "t": 1765550000.12, "key": "<sha256>", "endpoint": "nim-llama-3.1-8b",
     "model": "meta/llama-3.1-8b-instruct", "url": "https://.../v1/chat/completions",
     "request": {...body...}, "outcome": "ok", "response": {...body...},
     "latency_s": 1.93, "attempts": [{"status": 429, "latency_s": 0.1, ...}, ...]}

or, when the call failed for good, ``"outcome": "error", "error": {"code":
"TIMEOUT", "message": "..."}``. Headers (and so API keys) are never written. Image
data URLs in requests are replaced by their SHA-256 unless ``redact_images=False``;
the ``key`` is computed on the unredacted request, so replay still matches.

Replay (:class:`Replayer`) answers a request with the recorded outcome of the same
request (same API path and body, hashed canonically). Identical requests that were
recorded several times (e.g. 10 trials at temperature > 0) are answered in recorded
order; after the last one it starts again (``on_exhausted="cycle"``) or raises
(``"error"``). A request never seen raises :class:`ReplayMiss`, which the backend
reports as BACKEND_UNAVAILABLE, so a stale fixture fails loudly.

Pure Python (no rclpy, no HTTP).
"""

from __future__ import annotations

import copy
import hashlib
import json
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

FORMAT_VERSION = 1


class ReplayMiss(LookupError):
    """The replay file has no (or no more) answers for this request."""


def canonical_json(obj: Any) -> str:
    return json.dumps(obj, sort_keys=True, separators=(',', ':'), ensure_ascii=False,
                      allow_nan=False)


def request_key(api_path: str, body: Mapping[str, Any]) -> str:
    """Stable identity of a request: SHA-256 over the API path and canonical body."""
    h = hashlib.sha256()
    h.update(api_path.encode())
    h.update(b'\n')
    h.update(canonical_json(body).encode())
    return h.hexdigest()


def redact_images(body: Mapping[str, Any]) -> dict:
    """A copy of a chat body with each ``data:`` image URL replaced by its hash."""
    out = copy.deepcopy(dict(body))
    for msg in out.get('messages', ()) or ():
        content = msg.get('content') if isinstance(msg, dict) else None
        if not isinstance(content, list):
            continue
        for part in content:
            if isinstance(part, dict) and part.get('type') == 'image_url':
                url = (part.get('image_url') or {}).get('url', '')
                if isinstance(url, str) and url.startswith('data:'):
                    digest = hashlib.sha256(url.encode()).hexdigest()
                    part['image_url'] = {**part['image_url'],
                                         'url': f'redacted:sha256:{digest}',
                                         'bytes': len(url)}
    return out


class Recorder:
    """Appends one JSON line per logical call; thread-safe, flushed per line."""

    def __init__(self, path: str | Path, redact: bool = True):
        self.path = Path(path)
        self.redact = redact
        self._lock = threading.Lock()
        self.path.parent.mkdir(parents=True, exist_ok=True)
        # Line-buffered append: a crash loses at most the call in flight.
        self._f = open(self.path, 'a', buffering=1, encoding='utf-8')

    def record(self, *, key: str, endpoint: str, model: str, url: str,
               request: Mapping[str, Any], response: Mapping[str, Any] | None = None,
               error: Mapping[str, str] | None = None, latency_s: float = 0.0,
               attempts: list[dict] | None = None) -> None:
        entry = {
            'v': FORMAT_VERSION, 't': round(time.time(), 3), 'key': key,
            'endpoint': endpoint, 'model': model, 'url': url,
            'request': redact_images(request) if self.redact else dict(request),
            'outcome': 'ok' if error is None else 'error',
            'latency_s': round(float(latency_s), 4),
            'attempts': list(attempts or []),
        }
        if error is None:
            entry['response'] = response
        else:
            entry['error'] = dict(error)
        line = json.dumps(entry, ensure_ascii=False, default=str)
        with self._lock:
            if not self._f.closed:
                self._f.write(line + '\n')

    def close(self) -> None:
        with self._lock:
            if not self._f.closed:
                self._f.close()


@dataclass
class ReplayEntry:
    """One recorded outcome."""

    key: str
    outcome: str
    response: dict | None
    error: dict | None
    latency_s: float
    attempts: list = field(default_factory=list)
    line: int = 0


class Replayer:
    """Answers requests from a record file (see module docstring)."""

    def __init__(self, path: str | Path, on_exhausted: str = 'cycle'):
        if on_exhausted not in ('cycle', 'error'):
            raise ValueError(f'on_exhausted must be "cycle" or "error", got {on_exhausted!r}')
        self.path = Path(path)
        self.on_exhausted = on_exhausted
        self._lock = threading.Lock()
        self._entries: dict[str, list[ReplayEntry]] = {}
        self._next: dict[str, int] = {}
        self.skipped_lines = 0
        try:
            text = self.path.read_text(encoding='utf-8')
        except OSError as exc:
            raise ReplayMiss(f'cannot read replay file {self.path}: {exc}') from exc
        for n, line in enumerate(text.splitlines(), 1):
            line = line.strip()
            if not line:
                continue
            try:
                d = json.loads(line)
                entry = ReplayEntry(key=str(d['key']), outcome=str(d['outcome']),
                                    response=d.get('response'), error=d.get('error'),
                                    latency_s=float(d.get('latency_s', 0.0)),
                                    attempts=list(d.get('attempts') or []), line=n)
            except (ValueError, KeyError, TypeError):
                # A torn last line (recorder killed mid-write) must not void the file.
                self.skipped_lines += 1
                continue
            self._entries.setdefault(entry.key, []).append(entry)

    def __len__(self) -> int:
        return sum(len(v) for v in self._entries.values())

    def keys(self) -> list[str]:
        return list(self._entries)

    def lookup(self, key: str) -> ReplayEntry:
        """The next recorded outcome for ``key``; :class:`ReplayMiss` if none."""
        with self._lock:
            entries = self._entries.get(key)
            if not entries:
                raise ReplayMiss(f'replay file {self.path} has no recorded call for this '
                                 f'request (key {key[:12]}…); re-record it')
            i = self._next.get(key, 0)
            if i >= len(entries):
                if self.on_exhausted == 'error':
                    raise ReplayMiss(f'replay file {self.path}: all {len(entries)} recorded '
                                     f'answers for key {key[:12]}… are used')
                i = 0
            self._next[key] = i + 1
            return entries[i]
