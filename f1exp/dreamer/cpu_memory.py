"""Keep freed memory in the process (glibc malloc), so large CPU tensors reuse warm pages.

By default glibc serves every allocation above a (dynamic) threshold with a fresh mmap and
returns it with munmap on free, so each large temporary of an update costs page faults on first
touch. Measured on size1m, one thread: about 36,000 minor faults and 70 ms of kernel time per
update, 16 % of its CPU time; with these settings about 900 faults and 2 ms. The cost: the process
keeps its peak heap instead of returning it to the OS. No effect (and False) off glibc.
"""

from __future__ import annotations

import ctypes
import ctypes.util

# mallopt parameter numbers from glibc's malloc.h.
M_TRIM_THRESHOLD = -1
M_TOP_PAD = -2
M_MMAP_THRESHOLD = -3


def retain_freed_memory(mmap_threshold: int, trim_threshold: int, top_pad: int) -> bool:
    """Allocations below `mmap_threshold` bytes come from the heap; the heap keeps up to
    `trim_threshold` free bytes and grows `top_pad` bytes at a time. True if glibc took them."""
    name = ctypes.util.find_library("c")
    if name is None:
        return False
    try:
        libc = ctypes.CDLL(name)
        mallopt = libc.mallopt
    except (OSError, AttributeError):
        return False
    return all(
        mallopt(param, value) == 1
        for param, value in (
            (M_MMAP_THRESHOLD, mmap_threshold),
            (M_TRIM_THRESHOLD, trim_threshold),
            (M_TOP_PAD, top_pad),
        )
    )
