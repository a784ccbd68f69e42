"""Worker processes leave Ctrl-C to their parent (rs_panda_grasp/processes.py)."""

from __future__ import annotations

import signal

from rs_panda_grasp.processes import quiet_forkserver


def _sigint_disposition(_: int) -> bool:
    return signal.getsignal(signal.SIGINT) is signal.SIG_IGN


def test_forkserver_workers_ignore_sigint_and_the_parent_keeps_its_handler():
    before = signal.getsignal(signal.SIGINT)
    with quiet_forkserver().Pool(2) as pool:
        assert pool.map(_sigint_disposition, range(2)) == [True, True]
    assert signal.getsignal(signal.SIGINT) is before  # the parent still hears Ctrl-C
