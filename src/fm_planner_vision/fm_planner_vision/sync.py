"""A small approximate-time synchroniser (stand-in for message_filters, unavailable here).

Keeps a short queue per input stream and emits one tuple (one message per stream) as
soon as every stream has a message within ``slop`` seconds of the newest arrival's
stamp; everything at or before the matched stamps is then discarded, so each message is
used at most once and a late straggler never emits an old set after a newer one.

Pure Python; nothing here imports rclpy. The node feeds it header stamps in seconds.
"""

from __future__ import annotations

import math
from collections import deque
from typing import Any, Callable


class ApproximateSync:
    """Match messages of ``n`` streams by timestamp.

    Args:
        n: number of streams.
        slop: largest stamp difference inside one emitted set [s].
        queue_size: messages kept per stream (oldest dropped first).
        callback: called with the matched messages, in stream order.
        jump_back: a stamp this much older than the last emitted set means the clock
            jumped back: start over instead of dropping everything from now on [s].
    """

    def __init__(self, n: int, slop: float, queue_size: int = 10,
                 callback: Callable[..., Any] | None = None, jump_back: float = 3.0):
        if n < 1 or queue_size < 1:
            raise ValueError('need n >= 1 streams and queue_size >= 1')
        if not (slop >= 0.0 and math.isfinite(slop)):
            raise ValueError(f'slop must be finite and >= 0, got {slop}')
        self.n, self.slop, self.queue_size = n, float(slop), queue_size
        self.callback = callback
        self.jump_back = float(jump_back)
        self.queues: list[deque] = [deque(maxlen=queue_size) for _ in range(n)]
        self.emitted = 0
        self.dropped_late = 0
        self._last_emitted = -math.inf

    def add(self, stream: int, stamp: float, msg: Any):
        """Add a message; returns the matched tuple (also passed to callback) or None."""
        if not 0 <= stream < self.n:
            raise IndexError(f'stream {stream} not in 0..{self.n - 1}')
        if not math.isfinite(stamp):
            raise ValueError(f'non-finite stamp {stamp}')
        if stamp < self._last_emitted - self.jump_back:
            self.reset()  # the clock jumped back (sim restart, bag loop)
        if stamp <= self._last_emitted:
            self.dropped_late += 1  # older than a set already emitted: useless now
            return None
        q = self.queues[stream]
        q.append((stamp, msg))
        if len(q) > 1 and q[-2][0] > stamp:  # keep each queue sorted
            items = sorted(q, key=lambda e: e[0])
            q.clear()
            q.extend(items)
        picks = []
        for i, qi in enumerate(self.queues):
            if i == stream:
                picks.append((stamp, msg))
                continue
            best = None
            for st, m in qi:
                d = abs(st - stamp)
                if d <= self.slop and (best is None or d < abs(best[0] - stamp)):
                    best = (st, m)
            if best is None:
                return None
            picks.append(best)
        stamps = [p[0] for p in picks]
        if max(stamps) - min(stamps) > self.slop:
            return None
        newest = max(stamps)
        for qi in self.queues:
            while qi and qi[0][0] <= newest:
                qi.popleft()
        self._last_emitted = newest
        self.emitted += 1
        out = tuple(p[1] for p in picks)
        if self.callback is not None:
            self.callback(*out)
        return out

    def reset(self) -> None:
        """Forget everything (e.g. after the clock jumped back)."""
        for q in self.queues:
            q.clear()
        self._last_emitted = -math.inf
