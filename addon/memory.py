"""Memory for the progress reports: what this process holds in host memory (now and at its peak) and
what cudapt holds on the devices."""
from __future__ import annotations

import os
import resource

from . import _core


def host_bytes() -> int:
    """Resident memory of this process now (Linux /proc; 0 where that is not readable)."""
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):
        return 0


def peak_host_bytes() -> int:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024  # kilobytes on Linux


def device_bytes() -> int:
    """Device memory cudapt's buffers and textures hold, over every device."""
    return int(_core.cuda_bytes_held())


def mib(n: int) -> str:
    return f"{n / 2**20:.0f} MiB"
