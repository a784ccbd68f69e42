"""The paper's tanh-squashed Gaussian for PPO, in its two forms (``policy.squash: true`` and ``env``).

SB3 already has the squashed distribution (SAC's ``SquashedDiagGaussianDistribution``); it allows
``squash_output`` for PPO only with gSDE, so :class:`TanhGaussianActorCriticPolicy` swaps that
distribution into SB3's ``ActorCriticPolicy``. Shipped checkpoints pickle this class as
``rs_panda_grasp.train.TanhGaussianActorCriticPolicy``; that module re-exports it.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3.common.distributions import SquashedDiagGaussianDistribution
from stable_baselines3.common.policies import ActorCriticPolicy
from stable_baselines3.common.preprocessing import get_action_dim

from rs_panda_grasp.training.sections import squash_mode


class TanhGaussianActorCriticPolicy(ActorCriticPolicy):
    """SB3's actor-critic with the paper's tanh-squashed Gaussian instead of a clipped one.

    SB3 allows ``squash_output`` for PPO only with gSDE; this swaps in SB3's own
    ``SquashedDiagGaussianDistribution`` (SAC's) before the networks are built. Log-probabilities of
    stored actions are recomputed through atanh, both when sampling and when updating, so the PPO
    ratio starts at exactly 1; the entropy bonus uses SB3's -log_prob estimate (no closed form).

    ``mean_bound`` (None: unbounded, as SB3 and the paper) softly bounds the Gaussian's mean before
    the tanh, m -> b tanh(m / b), the way SB3's gSDE clips its mean. Why: an unbounded mean runs
    far past tanh's saturation, sampled actions round to +-1 in float32, their recomputed atanh is
    capped at ~8.3 far from the mean, and after one minibatch step the PPO ratio exp(new - old
    log-prob) overflows: measured, approx_kl reached 8e16 and the weights went NaN in 3 of 3
    fine-tuning runs within 29k-202k steps. With b = 3, tanh(b) = 0.995 and a sample needs ~10 std
    to saturate. The soft form keeps a gradient everywhere and leaves means within +-1 almost as they are.
    """

    def __init__(self, *args: Any, mean_bound: float | None = None, **kwargs: Any) -> None:
        self.mean_bound = mean_bound
        super().__init__(*args, **kwargs)

    def _build(self, lr_schedule: Callable[[float], float]) -> None:
        self.action_dist = SquashedDiagGaussianDistribution(get_action_dim(self.action_space))
        self._squash_output = True  # SB3 then maps actions to bounds instead of clipping them
        super()._build(lr_schedule)

    def _get_action_dist_from_latent(self, latent_pi: th.Tensor):
        mean_actions = self.action_net(latent_pi)
        if self.mean_bound is not None:
            mean_actions = self.mean_bound * th.tanh(mean_actions / self.mean_bound)
        return self.action_dist.proba_distribution(mean_actions, self.log_std)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        return {**super()._get_constructor_parameters(), "mean_bound": self.mean_bound}


class TanhActions(gym.ActionWrapper):
    """The tanh squash on the way to the env: the agent acts in pre-tanh space, the task gets tanh(u).

    Why (policy ``squash: env``): for a = tanh(u), u ~ N(m, s), log pi(a) = log N(u; m, s) - sum
    log(1 - tanh(u)^2), and the second term depends on the sample only, so PPO's ratio
    pi_new(a) / pi_old(a) equals N(u; m_new, s_new) / N(u; m_old, s_old) exactly. Storing u in the
    rollout (SB3's plain Gaussian policy, action space unbounded) and squashing here computes that
    ratio with no atanh. SB3's squashed distribution instead stores a = tanh(u) in float32 and
    recovers u by atanh: once the mean runs into saturation (the gripper's closing reward pays for
    a -> 1) samples round to exactly +-1, atanh is capped near 8.3 far from the true u, and the
    ratio overflows (measured: approx_kl inf at the first update of a run whose gripper mean was
    38; earlier fine-tuning runs went NaN). Only the entropy bonus differs: the Gaussian's.
    """

    #: SB3 needs a finite Box; tanh is 1 to float precision long before it (tanh(10) = 1 - 4e-9).
    PRE_TANH_BOUND = 100.0

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        shape = env.action_space.shape
        self.action_space = gym.spaces.Box(-self.PRE_TANH_BOUND, self.PRE_TANH_BOUND, shape=shape, dtype=np.float32)

    def action(self, action):
        return squash(action)


def squash(action: Any) -> np.ndarray:
    """tanh of a pre-tanh action, in float64 (what :class:`TanhActions` hands the task)."""
    return np.tanh(np.asarray(action, dtype=np.float64))


def tanh_in_env(stage_config: Mapping[str, Any]) -> bool:
    """Whether the stage's policy acts in pre-tanh space (PPO with ``policy.squash: env``)."""
    return stage_config.get("algo", "ppo") == "ppo" and squash_mode(stage_config.get("policy") or {}) == "env"
