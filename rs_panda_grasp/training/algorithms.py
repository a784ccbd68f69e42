"""The algorithms, SAC backends and activations a stage can name, defined once (names here, classes on demand).

The classes are looked up lazily so that validating a config (``curriculum --check``) does not
import torch and stable-baselines3 (nor flax for the SBX backend).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

#: algo name -> stable-baselines3 class name
ALGORITHMS: dict[str, str] = {"ppo": "PPO", "sac": "SAC"}
#: ``sac.backend`` values: sb3 (the default, stable-baselines3's torch SAC) and sbx (SBX's JAX SAC, training/sac_sbx.py).
SAC_BACKENDS: tuple[str, ...] = ("sb3", "sbx")
DEFAULT_SAC_BACKEND = "sb3"
#: activation name -> (torch.nn class name, flax.linen function name); leaky_relu: both default to slope 0.01.
ACTIVATION_NAMES: dict[str, tuple[str, str]] = {
    "relu": ("ReLU", "relu"),
    "tanh": ("Tanh", "tanh"),
    "elu": ("ELU", "elu"),
    "leaky_relu": ("LeakyReLU", "leaky_relu"),
}
#: activation name -> torch.nn class name (derived from ``ACTIVATION_NAMES``)
ACTIVATIONS: dict[str, str] = {name: torch_name for name, (torch_name, _) in ACTIVATION_NAMES.items()}


def algorithm_class(name: str) -> Any:
    """The stable-baselines3 class of an algorithm name (``KeyError`` for an unknown one)."""
    import stable_baselines3

    return getattr(stable_baselines3, ALGORITHMS[name])


def activation_class(name: str) -> Any:
    """The torch.nn module class of an activation name."""
    from torch import nn

    return getattr(nn, ACTIVATIONS[name])


def flax_activation(name: str) -> Any:
    """The flax.linen function of an activation name (the SBX backend's networks)."""
    import flax.linen as fnn

    return getattr(fnn, ACTIVATION_NAMES[name][1])


def sac_backend(stage_config: Mapping[str, Any]) -> str | None:
    """A SAC stage config's ``sac.backend`` (sb3 for stage.yaml files from before the key); None for other algos."""
    if stage_config.get("algo") != "sac":
        return None
    return (stage_config.get("sac") or {}).get("backend", DEFAULT_SAC_BACKEND)


def uses_sbx(stage_config: Mapping[str, Any]) -> bool:
    """Whether a stage config trains (or a checkpoint's stage.yaml was trained) with SAC on the SBX backend."""
    return sac_backend(stage_config) == "sbx"


def is_sbx_model(model: Any) -> bool:
    """Whether ``model`` is an SBX algorithm (its policy holds flax train states, not torch parameters)."""
    return hasattr(getattr(model, "policy", None), "actor_state")
