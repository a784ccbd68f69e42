"""Worker processes that leave Ctrl-C to their parent.

Why: a terminal's Ctrl-C goes to the whole process group, so every worker (DAgger's episode pool,
evaluation's pool, SubprocVecEnv) used to print a ``KeyboardInterrupt`` traceback of its own,
most often from inside its imports, before the parent had said anything. The parent alone decides
what an interrupt means (save a checkpoint, keep a DAgger round, stop its pool), so workers should
not hear it. A handler set in a worker's initializer comes too late (the imports of a forkserver
child run first), but a Python started with SIGINT ignored keeps it ignored, and forkserver's
children inherit the disposition its server started with.
"""

from __future__ import annotations

import multiprocessing
import signal
from multiprocessing import forkserver
from multiprocessing.context import BaseContext


_STARTED = False


def quiet_forkserver() -> BaseContext:
    """The forkserver context, its server (if not yet running) started with SIGINT ignored.

    Every user of forkserver here goes through this, so the server is one started this way. While
    it starts, this process ignores SIGINT too (a Ctrl-C then is lost), so a long command calls this
    once at its start (the curriculum runner does), and later calls leave the signal alone.
    """
    global _STARTED
    if _STARTED:
        return multiprocessing.get_context("forkserver")
    previous = signal.getsignal(signal.SIGINT)
    in_main_thread = True
    try:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    except ValueError:  # not the main thread (e.g. a Ray worker's): signals cannot be set, nor do they arrive
        in_main_thread = False
    try:
        forkserver.ensure_running()
        _STARTED = True
    finally:
        if in_main_thread:
            signal.signal(signal.SIGINT, previous)
    return multiprocessing.get_context("forkserver")
