"""Thread-safe counters of the completion node: scans, rejections by reason, errors, per-stage latency.

The worker records, the diagnostics timer and the periodic summary read `snapshot()`s.
"""

from __future__ import annotations

import statistics
import threading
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
                            self._errors, self._last_error, self._last_outcome, latency, dropped)
