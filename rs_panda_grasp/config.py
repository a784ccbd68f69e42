"""Curriculum YAML: schema, defaults, and validation before anything is trained or written.

A config file holds a run name, optional ``defaults`` merged into every stage, and an ordered list
of ``stages``. Mappings merge key by key (a stage's ``env_options.reward`` adds to or overrides the
defaults' weights term by term); scalars and lists replace. The ``reward`` mapping always starts
from the paper's baseline weights (``rewards.BASELINE_WEIGHTS``): a stage names only what it adds
or changes (``joint_limits: 1.0``), and a weight of 0 switches a term off. Everything a stage can set::

    run: full                       # output folder: runs/<run>/ (default: the file's stem)
    defaults: {...}                 # any stage key below
    stages:
      - name: base                  # folder runs/<run>/base/; letters, digits, _ and -
        env: PandaGraspCube         # a registered PandaGraspEnv task
        env_options: {horizon: 600, reward: {reach_distance: 0.6, ...}}
        algo: ppo                   # ppo | sac
        timesteps: 10000000
        seed: 0
        start_from: null            # null (scratch) | an earlier stage's name | a checkpoint path
        vec_env: dummy              # dummy (one process) | subproc (one worker per env)
        n_envs: 8
        device: cpu
        torch_threads: 1
        normalize: {obs: true, reward: false, clip_obs: 10.0}
        policy: {pi: [64, 64], vf: [128, 128], qf: [128, 128], activation: relu, squash: true,
                 mean_bound: null, log_std_init: 0.0, ortho_init: true}   # mean_bound: see train.py
                                    # squash (PPO): true = tanh-squashed Gaussian, log-probs of stored
                                    #   actions through atanh (SB3's squashed distribution); "env" = the
                                    #   same policy with the pre-tanh sample stored and tanh applied on the
                                    #   way to the env (exact PPO ratio, no atanh; see TanhActions);
                                    #   false = SB3's clipped Gaussian
        ppo: {...}                  # see PPO_DEFAULTS
        pretrain: {rounds: 0, ...}  # see PRETRAIN_DEFAULTS: clone the scripted grasp before PPO
        sac: {...}                  # see SAC_DEFAULTS
        checkpoint_every: 250000    # timesteps between checkpoints
        log_every: 1800             # timesteps between learning-curve rows
        eval_episodes: 10           # deterministic episodes after the stage
        scripted_start_final: null  # null | p: anneal env_options.scripted_start linearly to p
                                    #   over the stage (reverse curriculum handing over to q0 starts)
        save_replay_buffer: true    # SAC: keep the buffer with the latest checkpoint (for resume)
        select: last                # last | best: final/ holds the last weights, or the checkpoint
                                    #   (or last weights) with the best deterministic evaluation
        showcase: false             # true: after the stage, curve.png and video.mp4 (one evaluation
                                    #   episode) beside eval.json (the quick start's)

Every problem is reported as one line ``file: key: problem`` (:class:`ConfigError`); the CLI
turns it into exit status 2.
"""

from __future__ import annotations

import copy
import math
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from rs_panda_grasp.rewards import BASELINE_WEIGHTS

ALGOS = ("ppo", "sac")
VEC_ENVS = ("dummy", "subproc")
SELECTIONS = ("last", "best")
ACTIVATIONS = ("relu", "tanh", "elu", "leaky_relu")

#: The paper's PPO rollout: 3 episodes of 600 steps, summed over all envs.
PAPER_ROLLOUT_STEPS = 1800

# Table 4 of the paper. n_steps None means round(rollout_steps / n_envs), so that one rollout is
# 3 episodes' worth of steps whatever n_envs is (16 envs: 112 steps each, 1,792 in all; 8 envs:
# 225, 1,800). "60 minibatch updates per PPO update" maps to n_epochs: a ~1,800-step rollout in
# batches of 512 gives ceil(1800 / 512) = 4 minibatches per epoch (SB3 keeps the truncated last
# one, ~260 samples), and 15 epochs x 4 = 60 gradient steps per rollout.
PPO_DEFAULTS: dict[str, Any] = {
    "learning_rate": 3.0e-4,
    "rollout_steps": PAPER_ROLLOUT_STEPS,
    "n_steps": None,
    "batch_size": 512,
    "n_epochs": 15,
    "gamma": 0.99,
    "gae_lambda": 0.95,
    "clip_range": 0.2,
    "clip_range_vf": None,
    "normalize_advantage": True,
    "ent_coef": 1.0e-4,
    "vf_coef": 0.5,
    "max_grad_norm": 0.5,
    "target_kl": None,
}

# Table 4: replay buffer 1e5, target entropy -8 = -dim(A), batch 512, lr 3e-4; one gradient step per
# environment step (gradient_steps -1 = as many as steps collected across envs).
SAC_DEFAULTS: dict[str, Any] = {
    "learning_rate": 3.0e-4,
    "buffer_size": 100_000,
    "learning_starts": 10_000,
    "batch_size": 512,
    "tau": 0.005,
    "gamma": 0.99,
    "train_freq": 1,
    "gradient_steps": -1,
    "ent_coef": "auto",
    "target_entropy": -8.0,
    "target_update_interval": 1,
}

POLICY_DEFAULTS: dict[str, Any] = {
    "pi": [64, 64],
    "vf": [128, 128],
    "qf": [128, 128],
    "activation": "relu",
    "squash": True,
    "mean_bound": None,
    "log_std_init": 0.0,
    "ortho_init": True,
}

#: Demonstration initialisation (rs_panda_grasp/training/pretrain.py): rounds 0 = off (the paper's
#: random start). With rounds > 0 a PPO stage that starts from scratch first clones the scripted
#: grasp by DAgger (round 0 the script acts, later rounds the policy, sampling with exp(log_std)),
#: then fits the critic to returns; log_std also becomes PPO's initial exploration noise.
PRETRAIN_DEFAULTS: dict[str, Any] = {
    "rounds": 0,
    "episodes_per_round": 100,
    "epochs": 15,
    "batch_size": 2048,
    "learning_rate": 1.0e-3,
    "log_std": -1.5,
    "value_epochs": 20,
    # options of the scripted teacher (rs_panda_grasp.scripted.ScriptedGrasp fields), e.g.
    # {limit_push: 4.0} for a teacher that keeps the joints out of the limit band
    "teacher": {},
}

#: ``update: false`` freezes the observation statistics (e.g. those pretraining set from its data).
NORMALIZE_DEFAULTS: dict[str, Any] = {"obs": True, "reward": False, "clip_obs": 10.0, "clip_reward": 10.0, "update": True}

STAGE_DEFAULTS: dict[str, Any] = {
    "env": "PandaGraspCube",
    "env_options": {},
    "algo": "ppo",
    "timesteps": None,
    "seed": 0,
    "start_from": None,
    "vec_env": "dummy",
    # Measured (bench_train, PPO steps per CPU-second of the training process, this 2-core machine):
    # 8 envs 2,135, 12 envs 2,311, 16 envs 2,394-2,494; SubprocVecEnv loses here (FACTS.md).
    "n_envs": 16,
    "device": "cpu",
    "torch_threads": 1,
    "normalize": NORMALIZE_DEFAULTS,
    "policy": POLICY_DEFAULTS,
    "ppo": PPO_DEFAULTS,
    "sac": SAC_DEFAULTS,
    "pretrain": PRETRAIN_DEFAULTS,
    "checkpoint_every": 250_000,
    "log_every": PAPER_ROLLOUT_STEPS,
    "eval_episodes": 10,
    "scripted_start_final": None,
    "save_replay_buffer": True,
    "select": "last",
    "showcase": False,
}


def squash_mode(policy: dict[str, Any]) -> str:
    """``"atanh"`` (squash: true), ``"env"`` (squash: env) or ``"none"`` (squash: false)."""
    squash = policy.get("squash", True)
    return "env" if squash == "env" else ("atanh" if squash else "none")


class ConfigError(Exception):
    """A config problem, already phrased as one line ``file: key: problem``."""


class TrainingDiverged(Exception):
    """The policy's weights went NaN during learning (one line, naming the stage folder and step)."""


# ---------------------------------------------------------------------------- type checks
# Each check returns None when the value is fine, or a short description of what was expected.


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _int(minimum: int | None = None) -> Callable[[Any], str | None]:
    def check(v: Any) -> str | None:
        if isinstance(v, bool) or not isinstance(v, int):
            return "an integer"
        if minimum is not None and v < minimum:
            return f"an integer >= {minimum}"
        return None

    return check


def _float(minimum: float | None = None, exclusive: bool = False) -> Callable[[Any], str | None]:
    def check(v: Any) -> str | None:
        if not _is_number(v):
            return "a number"
        if minimum is not None and (v <= minimum if exclusive else v < minimum):
            return f"a number {'>' if exclusive else '>='} {minimum}"
        return None

    return check


def _bool(v: Any) -> str | None:
    return None if isinstance(v, bool) else "true or false"


def _choice(options: tuple[str, ...]) -> Callable[[Any], str | None]:
    return lambda v: None if v in options else f"one of {', '.join(options)}"


def _optional(check: Callable[[Any], str | None]) -> Callable[[Any], str | None]:
    def wrapped(v: Any) -> str | None:
        if v is None:
            return None
        problem = check(v)
        return None if problem is None else f"{problem} or null"

    return wrapped


def _layers(v: Any) -> str | None:
    ok = isinstance(v, list) and all(isinstance(n, int) and not isinstance(n, bool) and n > 0 for n in v)
    return None if ok else "a list of positive integers (layer sizes)"


def _mapping(v: Any) -> str | None:
    return None if isinstance(v, dict) else "a mapping"


def _str(v: Any) -> str | None:
    return None if isinstance(v, str) and v else "a non-empty string"


def _auto_or_float(v: Any) -> str | None:
    if isinstance(v, str) and (v == "auto" or re.fullmatch(r"auto_[0-9.eE+-]+", v)):
        return None
    return None if _is_number(v) and v > 0 else "'auto', 'auto_<initial value>' or a positive number"


def _auto_or_number(v: Any) -> str | None:
    return None if v == "auto" or _is_number(v) else "'auto' or a number"


#: ScriptedGrasp fields that pretraining sets itself (a teacher must be stateless and hold q0's hand rotation).
_TEACHER_FIXED = ("stateless", "hold_rotation")


def _teacher_problem(v: Any) -> str | None:
    """A mapping of numeric ScriptedGrasp fields (names and types checked against the dataclass)."""
    import dataclasses

    from rs_panda_grasp.scripted import ScriptedGrasp

    if not isinstance(v, Mapping):
        return "a mapping of ScriptedGrasp options"
    fields = {f.name: f for f in dataclasses.fields(ScriptedGrasp) if f.name not in _TEACHER_FIXED}
    for key, value in v.items():
        if key not in fields:
            return f"ScriptedGrasp options (unknown {key!r}; valid: {', '.join(fields)})"
        default = getattr(ScriptedGrasp, key)
        if isinstance(default, bool):
            if not isinstance(value, bool):
                return f"true or false for teacher.{key}"
        elif not _is_number(value):
            return f"a number for teacher.{key}"
    return None


PPO_SCHEMA = {
    "learning_rate": _float(0.0, exclusive=True),
    "rollout_steps": _int(2),
    "n_steps": _optional(_int(1)),
    "batch_size": _int(2),
    "n_epochs": _int(1),
    "gamma": _float(0.0),
    "gae_lambda": _float(0.0),
    "clip_range": _float(0.0, exclusive=True),
    "clip_range_vf": _optional(_float(0.0, exclusive=True)),
    "normalize_advantage": _bool,
    "ent_coef": _float(0.0),
    "vf_coef": _float(0.0),
    "max_grad_norm": _float(0.0, exclusive=True),
    "target_kl": _optional(_float(0.0, exclusive=True)),
}
SAC_SCHEMA = {
    "learning_rate": _float(0.0, exclusive=True),
    "buffer_size": _int(1),
    "learning_starts": _int(0),
    "batch_size": _int(1),
    "tau": _float(0.0),
    "gamma": _float(0.0),
    "train_freq": _int(1),
    "gradient_steps": _int(-1),
    "ent_coef": _auto_or_float,
    "target_entropy": _auto_or_number,
    "target_update_interval": _int(1),
}
POLICY_SCHEMA = {
    "pi": _layers,
    "vf": _layers,
    "qf": _layers,
    "activation": _choice(ACTIVATIONS),
    "squash": lambda v: None if v is True or v is False or v == "env" else "true, false or 'env'",
    "mean_bound": _optional(_float(0.0, exclusive=True)),
    "log_std_init": _float(),
    "ortho_init": _bool,
}
NORMALIZE_SCHEMA = {"obs": _bool, "reward": _bool, "clip_obs": _float(0.0, exclusive=True), "clip_reward": _float(0.0, exclusive=True), "update": _bool}
PRETRAIN_SCHEMA = {
    "rounds": _int(0),
    "episodes_per_round": _int(1),
    "epochs": _int(1),
    "batch_size": _int(1),
    "learning_rate": _float(0.0, exclusive=True),
    "log_std": _float(),
    "value_epochs": _int(0),
    "teacher": lambda v: _teacher_problem(v),
}
NESTED_SCHEMAS = {
    "ppo": PPO_SCHEMA,
    "sac": SAC_SCHEMA,
    "policy": POLICY_SCHEMA,
    "normalize": NORMALIZE_SCHEMA,
    "pretrain": PRETRAIN_SCHEMA,
}
STAGE_SCHEMA: dict[str, Callable[[Any], str | None]] = {
    "name": _str,
    "env": _str,
    "env_options": _mapping,
    "algo": _choice(ALGOS),
    "timesteps": _int(1),
    "seed": _int(0),
    "start_from": _optional(_str),
    "vec_env": _choice(VEC_ENVS),
    "n_envs": _int(1),
    "device": _str,
    "torch_threads": _int(1),
    "checkpoint_every": _int(1),
    "log_every": _int(1),
    "eval_episodes": _int(0),
    "scripted_start_final": _optional(lambda v: None if _is_number(v) and 0.0 <= v <= 1.0 else "a probability in [0, 1]"),
    "save_replay_buffer": _bool,
    "select": _choice(SELECTIONS),
    "showcase": _bool,
    **{key: _mapping for key in NESTED_SCHEMAS},
}
TOP_KEYS = ("run", "defaults", "stages")
NAME_RE = re.compile(r"[A-Za-z0-9][A-Za-z0-9_-]*")


# ---------------------------------------------------------------------------- resolved stages


@dataclass(frozen=True)
class Stage:
    """One resolved stage: every key filled in, ``start_from`` split into its kind."""

    index: int
    config: dict[str, Any]  # the full resolved mapping, as written to stage.yaml
    start_stage: str | None  # start_from naming an earlier stage
    start_path: Path | None  # start_from naming a checkpoint (stage dir, final/, step_N/ or model.zip)

    @property
    def name(self) -> str:
        return self.config["name"]

    @property
    def algo(self) -> str:
        return self.config["algo"]

    @property
    def algo_params(self) -> dict[str, Any]:
        return self.config[self.algo]

    def n_steps(self) -> int:
        """PPO steps per env per rollout: explicit ``n_steps`` or rollout_steps / n_envs, rounded."""
        ppo = self.config["ppo"]
        if ppo["n_steps"] is not None:
            return int(ppo["n_steps"])
        return max(1, round(ppo["rollout_steps"] / self.config["n_envs"]))


@dataclass(frozen=True)
class Curriculum:
    path: Path
    run: str
    stages: list[Stage]


def deep_merge(base: Mapping[str, Any], override: Mapping[str, Any]) -> dict[str, Any]:
    """``base`` updated by ``override``; nested mappings merge key by key, anything else replaces."""
    out = copy.deepcopy(dict(base))
    for key, value in override.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = deep_merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def _type_problem(value: Any, check: Callable[[Any], str | None]) -> str | None:
    problem = check(value)
    if problem is None:
        return None
    hint = ""
    if isinstance(value, str) and re.fullmatch(r"[-+]?[0-9]+[eE][-+]?[0-9]+", value):
        hint = f" (YAML reads {value} as a string; write it with a dot, e.g. {value.replace('e', '.0e', 1)})"
    return f"expected {problem}, got {type(value).__name__} {value!r}{hint}"


def _check_keys(where: str, mapping: Mapping[str, Any], schema: Mapping[str, Any], fail: Callable[[str, str], None]) -> None:
    for key, value in mapping.items():
        if key not in schema:
            fail(f"{where}{key}", f"unknown key; valid keys: {', '.join(schema)}")
        problem = _type_problem(value, schema[key])
        if problem:
            fail(f"{where}{key}", problem)
        if key in NESTED_SCHEMAS:
            _check_keys(f"{where}{key}.", value, NESTED_SCHEMAS[key], fail)


def registered_tasks() -> dict[str, type]:
    """Every robosuite env registered by this package (PandaGraspEnv subclasses), by name."""
    from robosuite.environments.base import REGISTERED_ENVS

    import rs_panda_grasp  # noqa: F401  (registers the tasks)
    from rs_panda_grasp.tasks.base import PandaGraspEnv

    return {k: v for k, v in REGISTERED_ENVS.items() if isinstance(v, type) and issubclass(v, PandaGraspEnv)}


def _check_env_options(env: str, options: Mapping[str, Any]) -> str | None:
    """Build the env once (and close it): the constructor rejects unknown or bad options."""
    from rs_panda_grasp.gym_env import GraspGymEnv

    try:
        GraspGymEnv(task=env, **options).close()
    except (TypeError, ValueError, AssertionError) as exc:
        return str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    return None


def _resolve(defaults: Mapping[str, Any], stage_raw: Mapping[str, Any], where: str, fail: Callable[[str, str], None]) -> dict[str, Any]:
    """Built-in defaults, then the file's defaults, then the stage; keys in schema order (as in stage.yaml)."""
    merged = deep_merge(deep_merge(STAGE_DEFAULTS, defaults), stage_raw)
    cfg = {key: merged[key] for key in STAGE_SCHEMA if key in merged}
    options = cfg["env_options"]
    if "reward" in options and not isinstance(options["reward"], dict):
        fail(f"{where}.env_options.reward", _type_problem(options["reward"], _mapping) or "")
    options["reward"] = {**BASELINE_WEIGHTS, **options.get("reward", {})}
    return cfg


def load_config(path: str | Path, *, check_envs: bool = True, check_checkpoints: bool = True) -> Curriculum:
    """Read and validate a curriculum file; raise :class:`ConfigError` on the first problem.

    ``check_envs`` builds each distinct (env, env_options) once so that a bad option fails here
    rather than after hours of earlier stages; ``check_checkpoints`` requires every ``start_from``
    path to hold a loadable checkpoint now.
    """
    path = Path(path)

    def fail(key: str, problem: str) -> None:
        raise ConfigError(f"{path}: {key}: {problem}")

    if not path.is_file():
        fail("(file)", "no such config file")
    try:
        raw = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        fail("(file)", "invalid YAML: " + " ".join(str(exc).split()))
    if not isinstance(raw, dict):
        fail("(file)", "expected a mapping with 'stages'")
    for key in raw:
        if key not in TOP_KEYS:
            fail(str(key), f"unknown key; valid top-level keys: {', '.join(TOP_KEYS)}")
    run = raw.get("run", path.stem)
    if not isinstance(run, str) or not NAME_RE.fullmatch(run):
        fail("run", f"expected a folder name (letters, digits, _ and -), got {run!r}")
    defaults = raw.get("defaults") or {}
    if not isinstance(defaults, dict):
        fail("defaults", _type_problem(defaults, _mapping) or "")
    if "name" in defaults:
        fail("defaults.name", "a stage name cannot have a default")
    _check_keys("defaults.", defaults, STAGE_SCHEMA, fail)
    stages_raw = raw.get("stages")
    if not isinstance(stages_raw, list) or not stages_raw:
        fail("stages", "expected a non-empty list of stages")

    tasks = registered_tasks() if check_envs else {}
    checked_envs: set[str] = set()
    stages: list[Stage] = []
    for i, stage_raw in enumerate(stages_raw):
        where = f"stages[{i}]"
        if not isinstance(stage_raw, dict):
            fail(where, "expected a mapping")
        _check_keys(f"{where}.", stage_raw, STAGE_SCHEMA, fail)
        cfg = _resolve(defaults, stage_raw, where, fail)
        name = cfg.get("name")
        if name is None:
            fail(f"{where}.name", "missing")
        if not NAME_RE.fullmatch(name):
            fail(f"{where}.name", f"expected a folder name (letters, digits, _ and -), got {name!r}")
        if any(s.name == name for s in stages):
            fail(f"{where}.name", f"duplicate stage name {name!r}")
        if cfg["timesteps"] is None:
            fail(f"{where}.timesteps", "missing")
        if check_envs:
            if cfg["env"] not in tasks:
                fail(f"{where}.env", f"unknown env {cfg['env']!r}; registered tasks: {', '.join(sorted(tasks))}")
            key = repr((cfg["env"], sorted(cfg["env_options"].items(), key=lambda kv: kv[0])))
            if key not in checked_envs:
                problem = _check_env_options(cfg["env"], cfg["env_options"])
                if problem:
                    fail(f"{where}.env_options", problem)
                checked_envs.add(key)
        if cfg["algo"] == "ppo" and cfg["ppo"]["batch_size"] > Stage(i, cfg, None, None).n_steps() * cfg["n_envs"]:
            fail(f"{where}.ppo.batch_size", "larger than one rollout (n_steps * n_envs)")
        start_stage, start_path = None, None
        start = cfg["start_from"]
        if start is not None:
            earlier = {s.name: s for s in stages}
            if start in earlier:
                start_stage = start
                if earlier[start].algo != cfg["algo"]:
                    fail(f"{where}.start_from", f"stage {start!r} trained {earlier[start].algo}, this stage uses {cfg['algo']}")
            elif start == name or any(s.get("name") == start for s in stages_raw[i:] if isinstance(s, dict)):
                fail(f"{where}.start_from", f"stage {start!r} does not come before this stage")
            elif check_checkpoints:
                start_path = Path(start)
                problem = _checkpoint_problem(start_path, cfg["algo"])
                if problem:
                    fail(f"{where}.start_from", problem)
                start_path = start_path.resolve()
                cfg["start_from"] = str(start_path)
            else:
                start_path = Path(start)
        stages.append(Stage(i, cfg, start_stage, start_path))
    return Curriculum(path=path, run=run, stages=stages)


def _checkpoint_problem(path: Path, algo: str) -> str | None:
    """Why ``path`` is not a loadable checkpoint for ``algo`` (None if it is)."""
    from rs_panda_grasp.train import CheckpointError, resolve_checkpoint

    if not path.exists():
        return f"{str(path)!r} is neither an earlier stage nor an existing checkpoint"
    try:
        ckpt = resolve_checkpoint(path)
    except CheckpointError as exc:
        return str(exc)
    trained = ckpt.stage_config.get("algo")
    if trained != algo:
        return f"checkpoint {str(path)!r} was trained with {trained}, this stage uses {algo}"
    return None


#: Where the shipped configs live: configs/ beside the package.
CONFIGS_DIR = Path(__file__).resolve().parent.parent / "configs"


def shipped_configs() -> list[Path]:
    """The configs that come with the repository: every configs/**/*.yaml, top folder first, then
    each subfolder (configs/practical/, configs/table3/, ...) in name order."""
    return sorted(CONFIGS_DIR.rglob("*.yaml"), key=lambda p: (len(p.relative_to(CONFIGS_DIR).parts), p.relative_to(CONFIGS_DIR).parts))


def stage_yaml(stage: Stage) -> str:
    """The resolved stage config as YAML (stage.yaml): its position in the run, then every key in schema order."""
    return yaml.safe_dump({"index": stage.index, **stage.config}, sort_keys=False, default_flow_style=None)


def make_stage(overrides: Mapping[str, Any], name: str = "stage") -> Stage:
    """A stage from keyword overrides of the defaults, checked like a config file (for benchmarks, tests)."""

    def fail(key: str, problem: str) -> None:
        raise ConfigError(f"(make_stage): {key}: {problem}")

    raw = {"name": name, "timesteps": 1, **overrides}
    _check_keys("", raw, STAGE_SCHEMA, fail)
    return Stage(0, _resolve({}, raw, "", fail), None, None)
