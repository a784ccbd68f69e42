"""Stopping DAgger after a round, as a Ctrl-C would, for the PPO and SAC resume tests."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest


class StopAfter(Exception):
    """Raised from the log callback: pretraining stops right after a round was saved."""


def stop_after_round(run: Callable[[Path, Callable[[str], None]], Any], folder: Path, round_index: int = 1) -> list[str]:
    """``run(folder, log)`` stopped at the log line of round ``round_index``; returns what ``folder`` then holds."""

    def log(line: str) -> None:
        if line.startswith(f"  pretrain round {round_index}:"):
            raise StopAfter

    with pytest.raises(StopAfter):
        run(folder, log)
    return sorted(p.name for p in folder.iterdir())
