"""Divergence: weights that went NaN or inf, told by the weights themselves (not by an error's text)."""

from __future__ import annotations

from pathlib import Path

import torch as th
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback

from rs_panda_grasp.training.algorithms import is_sbx_model


class TrainingDiverged(Exception):
    """The policy's weights went NaN during learning (one line, naming the stage folder and step)."""


def non_finite_parameters(model: BaseAlgorithm) -> list[str]:
    """Names of the policy's parameters (actor, critics, log_std, ...) holding NaN or inf, or a finite log_std
    whose std overflows to inf (torch then refuses the distribution as it refuses NaN); [] if none."""
    if is_sbx_model(model):  # SBX: flax parameter trees, no torch parameters
        from rs_panda_grasp.training.sac_sbx import non_finite_sbx_parameters

        return non_finite_sbx_parameters(model)
    bad = [name for name, p in model.policy.named_parameters() if not bool(th.isfinite(p).all())]
    log_std = getattr(model.policy, "log_std", None)
    if isinstance(log_std, th.Tensor) and "log_std" not in bad and not bool(th.isfinite(log_std.detach().exp()).all()):
        bad.append("log_std (its std overflows)")
    return bad


def diverged(stage_dir: Path, model: BaseAlgorithm) -> TrainingDiverged:
    """The one-line error of a stage whose weights went non-finite."""
    bad = non_finite_parameters(model)
    return TrainingDiverged(
        f"{stage_dir}: training diverged (non-finite in the policy: {', '.join(bad[:3])}{', ...' if len(bad) > 3 else ''}) "
        f"near step {model.num_timesteps:,}; checkpoints before it are kept and rerunning resumes from the latest; "
        "for the tanh-squashed policy set policy.mean_bound (e.g. 3.0)"
    )


class DivergenceGuard(BaseCallback):
    """Stops learning at the start of a rollout whose weights are no longer finite.

    It runs before the :class:`~rs_panda_grasp.training.callbacks.Checkpointer` in the callback
    list, so weights that went NaN in the last update are never saved as a checkpoint; the check is
    on the parameters themselves, not on the error torch raises when it meets them.
    """

    def __init__(self, stage_dir: Path) -> None:
        super().__init__()
        self.stage_dir = stage_dir

    def _on_rollout_start(self) -> None:
        if non_finite_parameters(self.model):
            raise diverged(self.stage_dir, self.model)

    def _on_step(self) -> bool:
        return True
