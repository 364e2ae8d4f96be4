"""glibc's allocator for a long-running node: pin the mmap threshold so the resident set stays flat.

By default glibc raises its mmap threshold each time a large block is freed (up to 32 MiB), so buffers of a
scan's size move from mmap to the heap one by one and the heap's floor ratchets up over the first thousand
scans (measured: +129 MB from scan 100 to 1,000 with the shipped kitti models). A fixed threshold keeps the
behaviour steady: at 8 MiB (`olsd soak`, 1,000 real scans at 10 Hz) the floor settles by scan 200-550 at
643-648 MB and then grows +0.2-0.4 MB to scan 1,000 at full speed (p50 844-856 ms), while glibc's 128 KiB
default, fixed, also stays flat (511 MB) but makes every scan-sized buffer a fresh mmap (p50 2.3 s).
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os

M_MMAP_THRESHOLD = -3  # mallopt parameter (malloc.h)
ENV = "MALLOC_MMAP_THRESHOLD_"
DEFAULT_THRESHOLD = 8 << 20  # bytes


def pin_mmap_threshold(nbytes: int = DEFAULT_THRESHOLD) -> bool:
    """Fix glibc's mmap threshold at `nbytes` (mallopt); True if set. Leaves a MALLOC_MMAP_THRESHOLD_ from the
    environment in charge (the user's choice) and does nothing off glibc (False)."""
    if ENV in os.environ:
        return False
    name = ctypes.util.find_library("c")
    if name is None:
        return False
    try:
        libc = ctypes.CDLL(name)
        return bool(libc.mallopt(ctypes.c_int(M_MMAP_THRESHOLD), ctypes.c_int(nbytes)))
    except (OSError, AttributeError):
        return False
