"""Policies that evaluation and video share: a trained checkpoint, the scripted grasp, random.

Each policy has ``reset(env)`` (at every episode start) and ``__call__(obs) -> action``.
A checkpoint policy applies its saved VecNormalize observation statistics, then acts
deterministically, exactly as it would have been evaluated during training.
"""

from __future__ import annotations

import argparse
import pathlib
from typing import Any

import numpy as np

from rs_panda_grasp.rollout import Policy
from rs_panda_grasp.scripted import ScriptedGrasp
from rs_panda_grasp.tasks.base import PandaGraspEnv
from rs_panda_grasp.tasks.state import (
    ACTION_DIM,
    ARM_DOF,
    STATE_DIM,
    hide_object_orientation,
    observes_object_orientation,
)

BUILTIN = ("scripted", "teacher", "random", "zero", "limit_exit")
#: Where evaluation outside training starts by default (episode i has seed HELD_OUT_SEED + i): evaluate, stress,
#: envelope, deploy_check, video and the report. Training draws none of these: a stage seeded s seeds its envs
#: s + 0..n_envs-1 (so seed 3 is env 3's first training start), its own evaluation and checkpoint selection
#: s + 10,000 and s + 20,000, DAgger 1,000,000 and up.
HELD_OUT_SEED = 424_242
__all__ = [
    "BUILTIN", "HELD_OUT_SEED", "CheckpointPolicy", "LimitExitPolicy", "Policy", "RandomPolicy", "ScriptedPolicy", "TeacherPolicy", "ZeroPolicy",
    "load", "parse_teacher_spec",
]


class ScriptedPolicy:
    """The Jacobian-based scripted grasp (reaches, closes, lifts)."""

    name = "scripted"

    def __init__(self, **options: Any) -> None:
        self.script = ScriptedGrasp(**options)

    def reset(self, env: PandaGraspEnv) -> None:
        self.script.reset(env)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return self.script(obs)


class TeacherPolicy:
    """The script as pretraining's DAgger teacher runs it: stateless, holding q0's hand rotation.

    ``options`` are further ScriptedGrasp fields, as in a config's ``pretrain.teacher``
    (``teacher:limit_push=2.0,descend_funnel=4.0`` on the command line).
    """

    def __init__(self, **options: Any) -> None:
        self.options = options
        self.name = "teacher" + "".join(f" {k}={v}" for k, v in options.items())

    def reset(self, env: PandaGraspEnv) -> None:
        from rs_panda_grasp.scripted import nominal_hand_rotation

        self.script = ScriptedGrasp(stateless=True, hold_rotation=nominal_hand_rotation(env), **self.options)
        self.script.reset(env)

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return self.script(obs)


def parse_teacher_spec(spec: str) -> dict[str, Any]:
    """``teacher`` or ``teacher:key=value,...`` -> ScriptedGrasp options, checked as a config's ``pretrain.teacher``."""
    import yaml

    from rs_panda_grasp.training.checks import teacher as teacher_problem

    _, _, rest = spec.partition(":")
    options: dict[str, Any] = {}
    for item in filter(None, (part.strip() for part in rest.split(","))):
        key, eq, value = item.partition("=")
        if not eq:
            raise ValueError(f"{spec!r}: teacher option {item!r} must look like key=value")
        if key.strip() in options:  # as a repeated --env-option is refused: which one was meant?
            raise ValueError(f"{spec!r}: teacher option {key.strip()!r} is given twice")
        options[key.strip()] = yaml.safe_load(value)
    problem = teacher_problem(options)
    if problem is not None:
        raise ValueError(f"{spec!r}: expected {problem}")
    return options


class RandomPolicy:
    """Uniform random actions, seeded per episode from the env's seeded generator.

    Seeding at each ``reset`` (not once per process) makes an episode's actions a function of its
    seed alone, so evaluation gives the same episodes whatever the number of workers.
    """

    name = "random"

    def __init__(self, seed: int = 0) -> None:
        self.seed = seed
        self.rng = np.random.default_rng(seed)

    def reset(self, env: PandaGraspEnv) -> None:
        self.rng = np.random.default_rng([self.seed, int(env.rng.integers(2**63))])

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return self.rng.uniform(-1.0, 1.0, ACTION_DIM)


class ZeroPolicy:
    """Holds still with the gripper open: a floor for every metric."""

    name = "zero"

    def reset(self, env: PandaGraspEnv) -> None:
        pass

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return np.array([0.0] * ARM_DOF + [-1.0])


class LimitExitPolicy:
    """Drives every joint inside the limit band straight out of it at full speed; the rest hold still.

    A floor for the joint-limit metric (% of steps with any joint in the band) that the *starts*
    alone set: with 2% joint noise around q0, whose elbow sits 0.0002 rad outside its band, about
    half the starts begin inside it, and under the paper's velocity gains the elbow needs ~15
    steps at a saturated command to leave (``evaluate limit_exit``). No policy that must also move
    the hand can leave faster.
    """

    name = "limit_exit"

    def reset(self, env: PandaGraspEnv) -> None:
        self.env = env

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        env = self.env
        q = env._mj_data.qpos[env._arm_qpos]
        band = env._joint_band  # the task's own band (rewards.joint_limit_band of its limits and tolerance)
        arm = np.where(q - env._joint_low < band, 1.0, 0.0) - np.where(env._joint_high - q < band, 1.0, 0.0)
        return np.concatenate([arm, [-1.0]])


def policy_notes(policy: Any) -> dict[str, str]:
    """What an evaluation's record says of the policy beyond its name: the weights of an unfinished stage, a blind one."""
    notes = {}
    if getattr(policy, "unfinished_weights", None) is not None:
        notes["weights"] = f"{policy.unfinished_weights} (the stage is unfinished: no final/, so its latest checkpoint)"
    if not getattr(policy, "sees_object_orientation", True):  # it feeds itself the upright quaternion, whatever the task
        notes["policy_object_orientation"] = "ignored (trained with observe_object_orientation false)"
    return notes


class CheckpointPolicy:
    """A trained SB3 policy with its observation normalisation, acting deterministically.

    Not :class:`rs_panda_grasp.training.evaluation.ModelPolicy`: this one casts observations to
    float32 before normalising (as the shipped evaluations were made), that one normalises in float64
    (as in-training evaluation always has); merging them would move results by rounding.
    """

    def __init__(self, path: str | pathlib.Path) -> None:
        from rs_panda_grasp.training.checkpoints import load_policy
        from rs_panda_grasp.training.policy import tanh_in_env

        self.path = pathlib.Path(path)
        self.model, self.normalizer, self.stage_config = load_policy(self.path)
        shape = tuple(self.model.observation_space.shape or ())
        if shape != (STATE_DIM,):
            raise ValueError(f"{self.path}: checkpoint expects observations of shape {shape}, the tasks give ({STATE_DIM},)")
        if self.normalizer is None:
            raise ValueError(
                f"{self.path}: no vecnormalize.pkl beside the model; the policy was trained on normalised "
                "observations and cannot be evaluated without their statistics"
            )
        self.name = str(self.path)
        #: A stage folder without final/ loads its latest checkpoint: which one, for the record (None otherwise).
        self.unfinished_weights = None
        if (self.path / "stage.yaml").is_file() and not (self.path / "final" / "model.zip").is_file():
            from rs_panda_grasp.training.checkpoints import latest_checkpoint

            self.unfinished_weights = latest_checkpoint(self.path)
        self.tanh = tanh_in_env(self.stage_config)  # the policy acts in pre-tanh space (squash: env)
        self.sees_object_orientation = observes_object_orientation(self.env_options)

    def reset(self, env: PandaGraspEnv) -> None:
        pass

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        if not self.sees_object_orientation:  # trained blind to it: blind on any task
            obs = obs.copy()
            hide_object_orientation(obs)
        normed = self.normalizer.normalize_obs(obs[None, :].astype(np.float32))
        action, _ = self.model.predict(normed, deterministic=True)
        action = np.asarray(action, dtype=np.float64).reshape(-1)
        return np.tanh(action) if self.tanh else action

    @property
    def env_name(self) -> str | None:
        return self.stage_config.get("env")

    @property
    def env_options(self) -> dict:
        return dict(self.stage_config.get("env_options") or {})


def load(spec: str) -> Policy:
    """``scripted``, ``teacher[:key=value,...]``, ``random``, ``zero``, ``limit_exit``, a checkpoint path (stage dir, final/, step_N/ or model.zip)
    or an exported policy (``.onnx`` or ``.pt`` from :mod:`rs_panda_grasp.export`)."""
    if spec == "scripted":
        return ScriptedPolicy()
    if spec == "teacher" or spec.startswith("teacher:"):
        return TeacherPolicy(**parse_teacher_spec(spec))
    if spec == "random":
        return RandomPolicy()
    if spec == "zero":
        return ZeroPolicy()
    if spec == "limit_exit":
        return LimitExitPolicy()
    path = pathlib.Path(spec)
    if not path.exists():
        raise FileNotFoundError(f"checkpoint {spec!r} does not exist (or use one of: {', '.join(BUILTIN)})")
    if path.is_file() and path.suffix in (".onnx", ".pt"):
        from rs_panda_grasp.export import ExportedPolicy

        return ExportedPolicy(path)
    return CheckpointPolicy(path)


def parse_env_options(items: list[str] | None, what: str = "env option") -> dict:
    """``key=value`` pairs from the command line; values parsed as YAML (numbers, lists, mappings)."""
    import yaml

    options: dict = {}
    for item in items or []:
        if "=" not in item:
            raise ValueError(f"{what} {item!r} must look like key=value")
        key, value = (part.strip() for part in item.split("=", 1))
        if not key:
            raise ValueError(f"{what} {item!r} has no key before '='")
        if key in options:
            raise ValueError(f"{what} {key} is given twice ({key}={yaml.safe_dump(options[key]).splitlines()[0]} and {item}): give it once")
        try:
            options[key] = yaml.safe_load(value)
        except yaml.YAMLError as error:
            reason = " ".join(str(getattr(error, "problem", None) or error).split())
            raise ValueError(f"{what} {key}: {value!r} is not a YAML value ({reason}); e.g. 0.02, [0.08,0.08], true") from None
    return options


def check_episode_counts(episodes: int, workers: int | None = None) -> None:
    """Refuse, before anything runs, an episode count below 1 or a worker count below 1 (None: the default)."""
    if episodes < 1:
        raise ValueError(f"episodes must be >= 1, got {episodes}")
    if workers is not None and workers < 1:
        raise ValueError(f"workers must be >= 1 (leave it out for min(2, cores)), got {workers}")


def _whole_number(value: str, minimum: int, what: str) -> int:
    try:
        number = int(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{what} is a whole number >= {minimum}, got {value!r}") from None
    if number < minimum:
        raise argparse.ArgumentTypeError(f"{what} is a whole number >= {minimum}, got {number}")
    return number


def seed_argument(value: str) -> int:
    """argparse ``type`` of a seed: a whole number >= 0 (numpy's generators refuse negative seeds)."""
    return _whole_number(value, 0, "a seed")


def count_argument(value: str) -> int:
    """argparse ``type`` of a count (steps, repeats, envs, rollouts): a whole number >= 1, refused at parse time,
    since zero measures or runs nothing and would only fail (or print a meaningless 0) after the work before it."""
    return _whole_number(value, 1, "a count")


def add_rollout_arguments(parser: Any, episodes: int, seed: int, json_output: bool = True) -> None:
    """The options every command that runs a policy shares: env, env options, episodes, seed, JSON output
    (``json_output`` False: the command writes one JSON per row under its ``--out`` instead)."""
    from rs_panda_grasp.files import result_file

    parser.add_argument("--env", help="task name (default: the policy's training env, with its training options; "
                                      "naming any env, the same one included, starts from that env's defaults)")
    parser.add_argument("--env-option", action="append", metavar="KEY=VALUE",
                        help="task option, repeatable (docs/tasks.md); the value is YAML: 0.02, [0.08,0.08], true")
    parser.add_argument("--episodes", type=int, default=episodes, help=f"deterministic episodes (default {episodes})")
    parser.add_argument("--seed", type=seed_argument, default=seed, help=f"episode i has seed SEED + i (default {seed}{', held out of training' if seed == HELD_OUT_SEED else ''})")
    if json_output:
        parser.add_argument("--json", type=result_file(".json"), help="also write the result here (a .json file)")
