"""Numpy's BLAS on one thread wherever the scripted teacher computes.

Why: OpenBLAS's threaded kernels round the teacher's small solves (6x7 Jacobians) differently from
its single-threaded ones, by ~1e-14 a step, and a closed loop (the teacher acting, or DAgger
labelling a policy's states) amplifies that to ~1e-5 within 400 steps. Without a limit, the same
command gave other DAgger data depending on the machine's core count and ``OMP_NUM_THREADS``. One
thread also costs nothing here: these matrices are far too small for threads to pay.
``tests/test_teacher_actions.py`` replays recorded teacher episodes bit for bit under this limit.
"""

from __future__ import annotations

from threadpoolctl import threadpool_limits


def single_blas_thread() -> threadpool_limits:
    """A context (or, called alone, a standing setting) holding numpy's BLAS to one thread."""
    return threadpool_limits(limits=1, user_api="blas")
