"""The algorithms and activations a stage can name, defined once (names here, classes on demand).

The classes are looked up lazily so that validating a config (``curriculum --check``) does not
import torch and stable-baselines3.
"""

from __future__ import annotations

from typing import Any

#: algo name -> stable-baselines3 class name
ALGORITHMS: dict[str, str] = {"ppo": "PPO", "sac": "SAC"}
#: activation name -> torch.nn class name
ACTIVATIONS: dict[str, str] = {"relu": "ReLU", "tanh": "Tanh", "elu": "ELU", "leaky_relu": "LeakyReLU"}


def algorithm_class(name: str) -> Any:
    """The stable-baselines3 class of an algorithm name (``KeyError`` for an unknown one)."""
    import stable_baselines3

    return getattr(stable_baselines3, ALGORITHMS[name])


def activation_class(name: str) -> Any:
    """The torch.nn module class of an activation name."""
    from torch import nn

    return getattr(nn, ACTIVATIONS[name])
