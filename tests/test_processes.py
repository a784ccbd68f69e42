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


def test_the_graceful_interrupt_puts_the_sigint_handler_back_even_when_learn_raises():
    """SB3 calls _on_training_end only when learn returns; the stage calls restore() in a finally, so a divergence
    or a second Ctrl-C does not leave the callback's handler installed to swallow the next Ctrl-C."""
    from rs_panda_grasp.training.callbacks import GracefulInterrupt

    before = signal.getsignal(signal.SIGINT)
    interrupt = GracefulInterrupt()
    interrupt._on_training_start()
    assert signal.getsignal(signal.SIGINT) is not before
    signal.raise_signal(signal.SIGINT)  # the first Ctrl-C only asks
    assert interrupt.requested and not interrupt._on_step()
    interrupt.restore()
    interrupt.restore()  # idempotent: _on_training_end may call it again
    assert signal.getsignal(signal.SIGINT) is before
