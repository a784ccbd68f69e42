"""SB3 models of a stage: built from scratch, warm-started from another stage, or resumed."""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import Any

from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.save_util import load_from_zip_file, recursive_setattr
from stable_baselines3.common.utils import LinearSchedule
from stable_baselines3.common.vec_env import VecEnv, VecNormalize

from rs_panda_grasp.training.algorithms import activation_class, algorithm_class, uses_sbx
from rs_panda_grasp.training.checkpoints import ACTING_OVERRIDE, Checkpoint, CheckpointError
from rs_panda_grasp.training.config import Stage
from rs_panda_grasp.training.envs import configure_normalizer
from rs_panda_grasp.training.policy import TanhGaussianActorCriticPolicy
from rs_panda_grasp.training.sac_sbx import build_sbx_model, load_sbx
from rs_panda_grasp.training.sections import squash_mode


def algo_kwargs(stage: Stage) -> dict[str, Any]:
    """SB3 constructor arguments of the stage (hyperparameters, networks, seed, device)."""
    cfg, params, pol = stage.settings, stage.algo_params, stage.section("policy")
    activation = activation_class(pol.activation)
    common = {"seed": cfg.seed, "device": cfg.device, "verbose": 0}
    if stage.algo == "ppo":
        kwargs = {k: v for k, v in params.items() if k not in ("rollout_steps", "n_steps", "learning_rate_final")}
        if params.get("learning_rate_final") is not None:
            kwargs["learning_rate"] = learning_rate_schedule(params["learning_rate"], params["learning_rate_final"])
        policy_kwargs = {
            "net_arch": {"pi": list(pol.pi), "vf": list(pol.vf)},
            "activation_fn": activation,
            "log_std_init": pol.log_std_init,
            "ortho_init": pol.ortho_init,
        }
        if squash_mode(cfg.policy) == "atanh":
            policy = TanhGaussianActorCriticPolicy
            if pol.mean_bound is not None:
                policy_kwargs["mean_bound"] = pol.mean_bound
        else:
            policy = "MlpPolicy"
        return {"policy": policy, "n_steps": stage.n_steps(), "policy_kwargs": policy_kwargs, **kwargs, **common}
    policy_kwargs = {"net_arch": {"pi": list(pol.pi), "qf": list(pol.qf)}, "activation_fn": activation}
    params = {k: v for k, v in params.items() if k != "backend"}  # sb3 here; sbx: training/sac_sbx.py
    return {"policy": "MlpPolicy", "policy_kwargs": policy_kwargs, **params, **common}


def learning_rate_schedule(start: float, final: float) -> LinearSchedule:
    """``start`` at the stage's first update to ``final`` at its last, held there if a rollout overshoots
    ``timesteps``. SB3 drives it by ``num_timesteps / total``, so a resumed stage continues the same line."""
    return LinearSchedule(start, final, end_fraction=1.0)


def load_weights(model: BaseAlgorithm, model_zip: Path) -> None:
    """Copy every network, optimizer state and learned variable (SAC's entropy coefficient) from a checkpoint.

    SB3's ``set_parameters`` copies the networks and optimizers only; the loop after it copies the
    learned tensors that ``load`` would restore (not used: it also restores the old hyperparameters).
    """
    _, params, variables = load_from_zip_file(model_zip, device=model.device)
    try:
        model.set_parameters(params, exact_match=True, device=model.device)
    except RuntimeError as error:  # the config check compares the policy sections; this is what slips past it
        first = str(error).strip().splitlines()
        raise CheckpointError(f"{model_zip}: its networks do not fit this stage's policy ({first[1].strip() if len(first) > 1 else first[0]})") from None
    for name, value in (variables or {}).items():
        recursive_setattr(model, f"{name}.data", value.data)


def build_model(stage: Stage, venv: VecEnv, start: Checkpoint | None = None) -> tuple[BaseAlgorithm, VecNormalize]:
    """A new model for the stage: from scratch, or warm-started from ``start``'s weights and statistics.

    Hyperparameters always come from this stage; only the learned state (policy and value or
    Q networks, optimizer moments, entropy coefficient, VecNormalize statistics) is carried over,
    so a fine-tuning stage can change the reward, the scene or the learning rate.
    """
    if start is None:
        norm = stage.section("normalize")
        vecnorm = VecNormalize(venv, norm_obs=norm.obs, norm_reward=norm.reward, gamma=stage.algo_params["gamma"])
    else:
        vecnorm = VecNormalize.load(str(start.vecnormalize_path), venv)
    configure_normalizer(vecnorm, stage)
    if uses_sbx(stage.config):
        return build_sbx_model(stage, vecnorm, start.model_path if start is not None else None), vecnorm
    with warnings.catch_warnings():
        # 1,800 steps in batches of 512 leave a truncated 4th minibatch of 264, as documented in sections.py.
        warnings.filterwarnings("ignore", message="You have specified a mini-batch size")
        model = algorithm_class(stage.algo)(env=vecnorm, **algo_kwargs(stage))
    if start is not None:
        load_weights(model, start.model_path)
    return model, vecnorm


def has_a_policy_from_the_start(stage: Stage, start: Path | Checkpoint | None) -> bool:
    """A SAC stage whose actor is worth acting from step 0: warm-started or cloned by DAgger."""
    return stage.algo == "sac" and (start is not None or stage.section("pretrain").rounds > 0)


def resume_model(stage: Stage, venv: VecEnv, ckpt: Checkpoint) -> tuple[BaseAlgorithm, VecNormalize]:
    """The stage's own latest checkpoint, as saved: weights, hyperparameters, num_timesteps, statistics."""
    vecnorm = configure_normalizer(VecNormalize.load(str(ckpt.vecnormalize_path), venv), stage)
    if uses_sbx(stage.config):
        model = load_sbx(ckpt.model_path, env=vecnorm)
    else:
        model = algorithm_class(stage.algo).load(str(ckpt.model_path), env=vecnorm, device=stage.settings.device)
    buffer = ckpt.directory / "replay_buffer.pkl"
    if stage.algo == "sac" and buffer.is_file():
        model.load_replay_buffer(str(buffer))
    elif stage.algo == "sac":
        refill_before_updating(model, stage.algo_params["learning_starts"])
    return model, vecnorm


def act_from_the_first_step(model: BaseAlgorithm) -> None:
    """Let a SAC model's actor choose its actions before ``learning_starts``; the updates still wait for it.

    SB3's off-policy learners (and SBX's, built on them) act uniformly at random until
    ``learning_starts``: right for a new actor, wrong for one warm-started, cloned by DAgger or already
    trained, whose policy would be ignored for those steps and whose buffer would fill with noise.
    """
    sample = type(model)._sample_action

    def sample_from_the_actor(learning_starts: int, action_noise: Any = None, n_envs: int = 1) -> Any:
        return sample(model, 0, action_noise, n_envs)

    setattr(model, ACTING_OVERRIDE, sample_from_the_actor)


def refill_before_updating(model: BaseAlgorithm, steps: int) -> None:
    """A checkpoint shipped without its (large) replay buffer resumes with an empty one: collect
    ``learning_starts`` fresh steps before the next update, as the run did at its start, instead of
    drawing 512-sample batches from the first few transitions."""
    warnings.warn(
        f"no replay_buffer.pkl beside the checkpoint at step {model.num_timesteps}: "
        f"refilling the buffer with {steps} steps before updating again",
        stacklevel=2,
    )
    model.learning_starts = model.num_timesteps + steps
    if model._n_updates > 0:  # a trained actor refills it, not uniform noise
        act_from_the_first_step(model)
