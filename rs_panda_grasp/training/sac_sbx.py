"""SAC on JAX: the SBX backend (package ``sbx-rl``, stable-baselines3's JAX sibling), an optional extra.

A SAC stage picks its implementation with ``sac.backend``::

    algo: sac
    sac:
      backend: sbx          # sb3 (default): stable-baselines3's torch SAC; sbx: sbx.SAC (JAX)

Install it with ``pip install -e '.[sbx]'`` (``./setup.sh`` does). Why: at ``configs/sac_base.yaml``'s
update ratio (one 512-sample update of the actor and twin 128-128 critics per env step) an update
is compute-bound on this 2-core machine, and SBX's jitted update (4 gradient steps per call, fused
by XLA) trains 1.6x (median of three runs) to 2.9x as many steps per second as SB3's (``python -m rs_panda_grasp.bench_train``;
numbers in the README). Everything else is the same algorithm with the same hyperparameters
(``target_update_interval`` must stay 1: SBX updates the target networks at every gradient step).

A stage on SBX writes the same checkpoint folders as one on SB3 (``model.zip`` from
``sbx.SAC.save``, ``vecnormalize.pkl``, ``checkpoint.json``, ``replay_buffer.pkl``); resuming,
warm-starting (``start_from`` a stage trained on SBX), evaluation (``load_policy``,
``CheckpointPolicy``) and export (:class:`SBXActorMean`, a torch copy of the flax actor) dispatch
on ``stage.yaml``'s ``sac.backend``. SB3 and SBX checkpoints do not mix: their weights live in
different containers (torch state dicts, flax parameter trees).

JAX on CPU runs one thread here (``XLA_FLAGS`` below, set before jax is first imported and only if
the caller did not set them), as torch does with ``torch_threads: 1``: measured, XLA's thread pool
made the update no faster on two shared cores.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import torch as th
from torch import nn

from rs_panda_grasp.training.algorithms import activation_class, flax_activation

INSTALL_HINT = "pip install -e '.[sbx]' (or: pip install sbx-rl)"
#: One XLA CPU thread, like ``torch_threads: 1``.
SINGLE_THREAD_XLA_FLAGS = "--xla_cpu_multi_thread_eigen=false intra_op_parallelism_threads=1"


class SBXMissing(ImportError):
    """A stage or checkpoint wants the SBX backend and ``sbx-rl`` is not installed."""


def sbx_available() -> bool:
    try:
        import_sbx()
    except SBXMissing:
        return False
    return True


def import_sbx() -> Any:
    """The ``sbx`` module, with JAX on one CPU thread unless XLA_FLAGS were set (raises :class:`SBXMissing`)."""
    if "jax" not in sys.modules and "XLA_FLAGS" not in os.environ:
        os.environ["XLA_FLAGS"] = SINGLE_THREAD_XLA_FLAGS
    try:
        import sbx
    except ImportError as exc:
        raise SBXMissing(f"sac.backend sbx needs the sbx-rl package ({exc}); install it with {INSTALL_HINT}") from None
    return sbx


def sbx_sac_class() -> type:
    return import_sbx().SAC


# ---------------------------------------------------------------------------- building, loading


def sbx_kwargs(stage: Any) -> dict[str, Any]:
    """``sbx.SAC`` constructor arguments of a stage (hyperparameters, networks, seed), as SB3's SAC gets them."""
    cfg, pol = stage.config, stage.config["policy"]
    params = {k: v for k, v in stage.algo_params.items() if k not in ("backend", "target_update_interval")}
    interval = stage.algo_params.get("target_update_interval", 1)
    if interval != 1:
        raise ValueError(f"stage {stage.name!r}: sac.backend sbx updates the target networks every step; "
                         f"target_update_interval must be 1, not {interval}")
    activation = flax_activation(pol["activation"])
    policy_kwargs = {"net_arch": {"pi": list(pol["pi"]), "qf": list(pol["qf"])}, "activation_fn": activation}
    return {"policy": "MlpPolicy", "policy_kwargs": policy_kwargs, "seed": cfg["seed"], "verbose": 0, **params}


def build_sbx_model(stage: Any, vecnorm: Any, start_model_zip: Path | None = None) -> Any:
    """A new SBX SAC for the stage on ``vecnorm``; with ``start_model_zip``, its learned state copied in."""
    model = sbx_sac_class()(env=vecnorm, **sbx_kwargs(stage))
    if start_model_zip is not None:
        copy_learned_state(model, load_sbx(start_model_zip))
    return model


def load_sbx(model_zip: str | Path, env: Any = None) -> Any:
    """An SBX SAC as saved (weights, optimizer moments, entropy coefficient, hyperparameters, num_timesteps)."""
    sac = sbx_sac_class()
    try:
        return sac.load(str(model_zip), env=env)
    except (KeyError, AttributeError, TypeError) as exc:
        raise ValueError(f"{model_zip}: not an SBX SAC model ({type(exc).__name__}: {exc}); was it trained with sac.backend sb3?") from None


def copy_learned_state(model: Any, source: Any) -> None:
    """Warm start: the source's actor, critics, target critics, optimizer moments and entropy coefficient.

    The model keeps its own hyperparameters (its optimizers' learning rates are set from its
    schedule at every update), so a fine-tuning stage can change them, as with SB3.
    """
    mine, theirs = model.policy, source.policy
    _check_same_shapes(mine.actor_state.params, theirs.actor_state.params, "actor")
    _check_same_shapes(mine.qf_state.params, theirs.qf_state.params, "critics")
    mine.actor_state = mine.actor_state.replace(params=theirs.actor_state.params, opt_state=theirs.actor_state.opt_state)
    mine.qf_state = mine.qf_state.replace(
        params=theirs.qf_state.params, target_params=theirs.qf_state.target_params, opt_state=theirs.qf_state.opt_state
    )
    model.ent_coef_state = model.ent_coef_state.replace(params=source.ent_coef_state.params, opt_state=source.ent_coef_state.opt_state)


def _check_same_shapes(a: Any, b: Any, what: str) -> None:
    import jax

    shapes_a = jax.tree_util.tree_map(np.shape, a)
    shapes_b = jax.tree_util.tree_map(np.shape, b)
    if shapes_a != shapes_b:
        raise ValueError(f"warm start: the checkpoint's {what} have other shapes ({shapes_b}) than this stage's ({shapes_a})")


def learned_arrays(model: Any) -> dict[str, np.ndarray]:
    """Every learned array of an SBX SAC by a flat name (actor/..., qf/..., qf_target/..., ent_coef/...)."""
    import jax

    trees = {
        "actor": model.policy.actor_state.params,
        "qf": model.policy.qf_state.params,
        "qf_target": model.policy.qf_state.target_params,
        "ent_coef": model.ent_coef_state.params,
    }
    out = {}
    for prefix, tree in trees.items():
        for path, leaf in jax.tree_util.tree_leaves_with_path(tree):
            out[prefix + jax.tree_util.keystr(path)] = np.asarray(leaf)
    return out


_ALL_FINITE: Any = None


def non_finite_sbx_parameters(model: Any) -> list[str]:
    """Names of an SBX model's learned arrays holding NaN or inf; [] if none.

    The divergence guard asks at every rollout (every env step for SAC), so the common answer is
    one jitted reduction and one transfer; names are looked up only when something is not finite.
    """
    global _ALL_FINITE
    import jax
    import jax.numpy as jnp

    if _ALL_FINITE is None:
        _ALL_FINITE = jax.jit(lambda trees: jnp.all(jnp.stack([jnp.all(jnp.isfinite(x)) for x in jax.tree_util.tree_leaves(trees)])))
    trees = (model.policy.actor_state.params, model.policy.qf_state.params, model.ent_coef_state.params)
    if bool(_ALL_FINITE(trees)):
        return []
    return [name for name, value in learned_arrays(model).items() if not np.isfinite(value).all()]


# ---------------------------------------------------------------------------- export


class SBXActorMean(nn.Module):
    """The pre-tanh Gaussian mean of an SBX SAC actor, as a torch MLP with the flax weights copied in.

    SBX's ``SquashedGaussianActor`` is Dense layers with the activation in between, then two heads:
    the mean (``Dense_<L>``) and the log std (``Dense_<L+1>``); the deterministic action is
    tanh(mean). Flax kernels are (in, out), torch weights (out, in).
    """

    def __init__(self, model: Any, activation: str) -> None:
        super().__init__()
        params = model.policy.actor_state.params["params"]
        hidden = len(model.policy.net_arch_pi)
        layers: list[nn.Module] = []
        for i in range(hidden + 1):
            dense = params[f"Dense_{i}"]
            kernel, bias = np.array(dense["kernel"], dtype=np.float32), np.array(dense["bias"], dtype=np.float32)
            linear = nn.Linear(kernel.shape[0], kernel.shape[1])
            with th.no_grad():
                linear.weight.copy_(th.from_numpy(np.ascontiguousarray(kernel.T)))
                linear.bias.copy_(th.from_numpy(bias))
            layers.append(linear)
            if i < hidden:
                layers.append(activation_class(activation)())
        self.net = nn.Sequential(*layers)

    def forward(self, x: th.Tensor) -> th.Tensor:
        return self.net(x)


def sbx_actor_mean(model: Any, stage_config: Mapping[str, Any]) -> SBXActorMean:
    return SBXActorMean(model, (stage_config.get("policy") or {}).get("activation", "relu")).eval()
