"""Thread-safe counters of the completion node: scans, rejections by reason, warnings, errors, per-stage
latency; and the per-message log throttle.

The worker records, the diagnostics timer and the periodic summary read `snapshot()`s.
"""

from __future__ import annotations

import math
import statistics
import threading
import time
from collections import Counter, deque
from dataclasses import dataclass, field

LATENCY_WINDOW = 100
"""Scans the median latency is taken over."""

NONE, COMPLETED, REJECTED, FAILED = "none", "completed", "rejected", "failed"
"""Outcome of the last scan handled (NONE before the first)."""


@dataclass(frozen=True)
class Latency:
    last_ms: float
    median_ms: float


@dataclass(frozen=True)
class Snapshot:
    """The counters at one instant. `dropped` is filled in by the owner of the queue."""

    received: int = 0
    processed: int = 0
    rejected: dict[str, int] = field(default_factory=dict)
    last_rejection: str = ""
    errors: int = 0
    last_error: str = ""
    last_outcome: str = NONE
    latency: dict[str, Latency] = field(default_factory=dict)
    dropped: int = 0
    warnings: int = 0
    last_warning: str = ""

    @property
    def rejected_total(self) -> int:
        return sum(self.rejected.values())


class Stats:
    """Counters and latency windows, safe to update from the worker and read from timers."""

    def __init__(self, window: int = LATENCY_WINDOW) -> None:
        self._lock = threading.Lock()
        self._window = window
        self.reset()

    def reset(self) -> None:
        with self._lock:
            self._received = 0
            self._processed = 0
            self._rejected: Counter[str] = Counter()
            self._last_rejection = ""
            self._errors = 0
            self._last_error = ""
            self._warnings = 0
            self._last_warning = ""
            self._last_outcome = NONE
            self._latency: dict[str, deque[float]] = {}

    def received(self) -> None:
        with self._lock:
            self._received += 1

    def rejected(self, reason: str, message: str) -> None:
        with self._lock:
            self._rejected[reason] += 1
            self._last_rejection = f"{reason}: {message}"
            self._last_outcome = REJECTED

    def warned(self, message: str) -> None:
        """An accepted cloud with something odd about it (e.g. its frame)."""
        with self._lock:
            self._warnings += 1
            self._last_warning = message

    def failed(self, message: str) -> None:
        with self._lock:
            self._errors += 1
            self._last_error = message
            self._last_outcome = FAILED

    def completed(self, timings_ms: dict[str, float]) -> None:
        with self._lock:
            self._processed += 1
            self._last_outcome = COMPLETED
            for stage, ms in timings_ms.items():
                self._latency.setdefault(stage, deque(maxlen=self._window)).append(float(ms))

    def snapshot(self, dropped: int = 0) -> Snapshot:
        with self._lock:
            latency = {stage: Latency(values[-1], statistics.median(values))
                       for stage, values in self._latency.items()}
            return Snapshot(self._received, self._processed, dict(self._rejected), self._last_rejection,
                            self._errors, self._last_error, self._last_outcome, latency, dropped,
                            self._warnings, self._last_warning)


class LogThrottle:
    """Whether to log a message now: each distinct message at most once per `period_s` (rclpy's throttle is
    per call site, so it would hide a different fault that follows within the period)."""

    def __init__(self, period_s: float, max_keys: int = 64) -> None:
        self._period_s = period_s
        self._max_keys = max_keys
        self._last: dict[str, float] = {}

    def __call__(self, message: str, now: float | None = None) -> bool:
        now = time.monotonic() if now is None else now
        if now - self._last.get(message, -math.inf) < self._period_s:
            return False
        if len(self._last) >= self._max_keys:  # forget the expired entries (hostile input: unbounded messages)
            self._last = {k: t for k, t in self._last.items() if now - t < self._period_s}
        self._last[message] = now
        return True
