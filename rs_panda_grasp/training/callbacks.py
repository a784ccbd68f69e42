"""Training callbacks, one concern each: Ctrl-C, checkpoints, the warm-start schedule, the progress bar.

SB3's ``CheckpointCallback`` saves every n calls of ``_on_step`` (mid-rollout, without our
VecNormalize and metadata in one atomic folder), so :class:`Checkpointer` saves between rollouts;
SB3's ``ProgressBarCallback`` shows no success rate, hence :class:`ProgressBar`.
"""

from __future__ import annotations

import signal
import threading
from pathlib import Path
from typing import Any

from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env import VecNormalize
from tqdm import tqdm

from rs_panda_grasp.training.checkpoints import save_checkpoint, step_folder
from rs_panda_grasp.training.progress import LearningCurve


def scripted_start_probability(start: float, final: float | None, num_timesteps: int, total: int) -> float:
    """The reverse curriculum's schedule: ``start`` annealed linearly to ``final`` over the stage."""
    if final is None:
        return start
    fraction = min(max(num_timesteps / max(total, 1), 0.0), 1.0)
    return start + (final - start) * fraction


class ScriptedStartSchedule(BaseCallback):
    """Sets every env's ``scripted_start`` from the schedule at each rollout (and so on resume too)."""

    def __init__(self, start: float, final: float | None, total: int) -> None:
        super().__init__()
        self.start, self.final, self.total = start, final, total
        self.current = start

    def _on_rollout_start(self) -> None:
        self.current = scripted_start_probability(self.start, self.final, self.num_timesteps, self.total)
        self.training_env.env_method("set_scripted_start", self.current)
        self.logger.record("grasp/scripted_start", self.current)

    def _on_step(self) -> bool:
        return True


class GracefulInterrupt(BaseCallback):
    """Ctrl-C during learning stops SB3 between two env steps instead of wherever the signal lands.

    A KeyboardInterrupt raised inside a library call (tensorboard's writer holds a lock while it
    queues an event) can leave that lock held, and the process then hangs at exit: seen once on a
    loaded machine. While ``learn`` runs, the first SIGINT only sets a flag; this callback ends the
    rollout at the next step, ``train_until_final`` saves a checkpoint and raises KeyboardInterrupt
    itself. A second SIGINT interrupts at once, as usual.
    """

    def __init__(self) -> None:
        super().__init__()
        self.requested = False
        self._previous: Any = None

    def _on_training_start(self) -> None:
        if threading.current_thread() is not threading.main_thread():
            return  # signal handlers can only be installed from the main thread (e.g. not in Ray workers' threads)
        self._previous = signal.getsignal(signal.SIGINT)

        def request(signum: int, frame: Any) -> None:
            if self.requested:  # the second Ctrl-C: do not wait
                raise KeyboardInterrupt
            self.requested = True

        signal.signal(signal.SIGINT, request)

    def _on_step(self) -> bool:
        return not self.requested

    def _on_training_end(self) -> None:
        self.restore()

    def restore(self) -> None:
        """Put the SIGINT handler of before ``learn`` back (idempotent; SB3 skips ``_on_training_end`` when learn raises)."""
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)
            self._previous = None


class Checkpointer(BaseCallback):
    """Saves ``checkpoints/step_<N>`` every ``every`` steps, at the start of a rollout (after the last update).

    Saving between rollouts keeps the weights and num_timesteps consistent: a resumed run repeats
    no update and skips none. SAC's replay buffer (large) is kept with the latest checkpoint only.
    """

    def __init__(self, stage_dir: Path, every: int, vecnorm: VecNormalize, curve: LearningCurve, replay_buffer: bool) -> None:
        super().__init__()
        self.stage_dir = stage_dir
        self.folder = stage_dir / "checkpoints"
        self.every = every
        self.vecnorm = vecnorm
        self.curve = curve
        self.replay_buffer = replay_buffer
        self._next = 0
        self.rollout_start = 0

    def _on_training_start(self) -> None:
        self.folder.mkdir(parents=True, exist_ok=True)
        self._next = (self.num_timesteps // self.every + 1) * self.every

    def _on_rollout_start(self) -> None:
        self.rollout_start = self.num_timesteps
        if self.num_timesteps >= self._next:
            self.save()
            self._next = (self.num_timesteps // self.every + 1) * self.every

    def _on_step(self) -> bool:
        return True

    def save_interrupted(self, on_policy: bool) -> None:
        """Ctrl-C: an on-policy rollout cut short is thrown away unlearned, so its checkpoint counts the steps up
        to that rollout's start (the weights are those of then): the resumed run collects it again, whole, and
        ends at the stage's timesteps. Only the normalisation statistics keep the cut rollout's observations."""
        if on_policy:
            self.model.num_timesteps = self.rollout_start
        self.save()

    def save(self) -> None:
        target = step_folder(self.stage_dir, self.model.num_timesteps)
        if target.exists():
            return
        save_checkpoint(self.model, self.vecnorm, target, self.curve.wall_seconds, self.replay_buffer)
        if self.replay_buffer:
            for old in self.folder.glob("step_*/replay_buffer.pkl"):
                if old.parent != target:
                    old.unlink()


class ProgressBar(BaseCallback):
    """A tqdm bar over the stage's timesteps, with the latest success rate and mean return."""

    def __init__(self, total: int, desc: str, curve: LearningCurve) -> None:
        super().__init__()
        self.total = total
        self.desc = desc
        self.curve = curve
        self.bar: tqdm | None = None
        self._shown = 0
        self._row: dict[str, float] = {}

    def _on_training_start(self) -> None:
        self._shown = self.num_timesteps
        self.bar = tqdm(total=self.total, initial=self._shown, desc=self.desc, unit="step", unit_scale=True, dynamic_ncols=True)

    def _on_step(self) -> bool:
        if self.num_timesteps - self._shown >= 500:
            if self.curve.latest and self.curve.latest is not self._row:
                self._row = self.curve.latest
                self.bar.set_postfix(success=f"{self._row['success_rate']:.0%}", ret=f"{self._row['mean_return']:.0f}", refresh=False)
            self.bar.update(self.num_timesteps - self._shown)
            self._shown = self.num_timesteps
        return True

    def _on_training_end(self) -> None:
        if self.bar is not None:
            self.bar.update(self.num_timesteps - self._shown)
            self.bar.close()
