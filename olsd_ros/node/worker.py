"""A bounded queue that keeps the newest items, and the worker thread that drains it.

The subscription callback only puts the message in the queue (O(1), never blocks the executor); when the
queue is full the oldest scan is dropped and counted, so inference always works on the newest scan.
"""

from __future__ import annotations

import threading
from collections import deque
from collections.abc import Callable
from typing import Generic, TypeVar

T = TypeVar("T")


class LatestQueue(Generic[T]):
    """Thread-safe FIFO of at most `capacity` items; putting into a full queue drops the oldest."""

    def __init__(self, capacity: int = 1) -> None:
        if capacity < 1:
            raise ValueError(f"queue capacity must be >= 1, got {capacity}")
        self._items: deque[T] = deque()
        self._capacity = capacity
        self._cond = threading.Condition()
        self._dropped = 0
        self._closed = False

    @property
    def dropped(self) -> int:
        """Items dropped because a newer one arrived while the queue was full (since the last clear)."""
        with self._cond:
            return self._dropped

    def __len__(self) -> int:
        with self._cond:
            return len(self._items)

    def put(self, item: T) -> bool:
        """Append `item`; True if the oldest item was dropped to make room."""
        with self._cond:
            dropped = len(self._items) >= self._capacity
            if dropped:
                self._items.popleft()
                self._dropped += 1
            self._items.append(item)
            self._cond.notify()
            return dropped

    def get(self, timeout: float | None = None) -> T | None:
        """The oldest item, waiting up to `timeout` s; None on timeout or once closed."""
        with self._cond:
            self._cond.wait_for(lambda: self._items or self._closed, timeout)
            if self._closed or not self._items:
                return None
            return self._items.popleft()

    def clear(self) -> None:
        """Forget the waiting items and the drop count."""
        with self._cond:
            self._items.clear()
            self._dropped = 0

    def close(self) -> None:
        """Wake every waiting `get` (which then returns None) and refuse to block again."""
        with self._cond:
            self._closed = True
            self._cond.notify_all()

    @property
    def closed(self) -> bool:
        with self._cond:
            return self._closed


class Worker(Generic[T]):
    """A thread calling `handle(item)` for each queued item and `idle()` every `poll_s` without one.

    Both callbacks must catch their own errors: an exception escaping them is a bug and stops the thread.
    """

    def __init__(self, queue: LatestQueue[T], handle: Callable[[T], None], idle: Callable[[], None],
                 poll_s: float = 0.1, name: str = "olsd_worker") -> None:
        self._queue = queue
        self._handle = handle
        self._idle = idle
        self._poll_s = poll_s
        self._thread = threading.Thread(target=self._run, name=name, daemon=True)

    def start(self) -> None:
        self._thread.start()

    def _run(self) -> None:
        while not self._queue.closed:
            item = self._queue.get(self._poll_s)
            if item is not None:
                self._handle(item)
            elif not self._queue.closed:
                self._idle()

    def stop(self, timeout: float = 5.0) -> bool:
        """Close the queue and wait for the current item to finish; True if the thread ended."""
        self._queue.close()
        if self._thread.is_alive():
            self._thread.join(timeout)
        return not self._thread.is_alive()
