"""Curriculum YAML: read, merge defaults, validate before anything is trained or written.

A config file holds a run name, optional ``defaults`` merged into every stage, and an ordered list
of ``stages``::

    run: full                       # output folder: runs/<run>/ (default: the file's stem)
    defaults: {...}                 # any stage key
    stages:
      - name: base
        env: PandaGraspCube
        env_options: {horizon: 600, reward: {reach_distance: 0.6, ...}}
        timesteps: 10000000
        ppo: {n_epochs: 5}
      - {name: tuned, start_from: base, timesteps: 1000000, env_options: {reward: {joint_limits: 1.0}}}
      - {name: sac, algo: sac, timesteps: 2000000, sac: {backend: sbx}}   # SAC on JAX (SBX, the sbx
                                    #   extra; training/sac_sbx.py): ~1.5x SB3's SAC training rate here

Every key a stage can set, with its default, check and doc, is a field of
:mod:`rs_panda_grasp.training.sections` (``StageSection`` and its nested sections). Mappings merge
key by key (a stage's ``env_options.reward`` adds to or overrides the defaults' weights term by
term); scalars and lists replace. The ``reward`` mapping always starts from the paper's baseline
weights (``rewards.BASELINE_WEIGHTS``): a stage names only what it adds or changes
(``joint_limits: 1.0``), and a weight of 0 switches a term off.

Every problem is reported as one line ``file: key: problem`` (:class:`ConfigError`); the CLI
turns it into exit status 2.
"""

from __future__ import annotations

import copy
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from rs_panda_grasp.plugins import PLUGIN_HINT
from rs_panda_grasp.rewards import BASELINE_WEIGHTS
from rs_panda_grasp.training import checks as C
from rs_panda_grasp.training.algorithms import ACTIVATIONS, ALGORITHMS, sac_backend, uses_sbx
from rs_panda_grasp.training.sections import (
    PAPER_ROLLOUT_STEPS,
    SECTIONS,
    SELECTIONS,
    VEC_ENVS,
    WARM_START_NOTE,
    NormalizeSection,
    PolicySection,
    PPOSection,
    PretrainSection,
    SACSection,
    SelectionSection,
    StageSection,
    defaults,
    policy_mismatch,
    schema,
    squash_mode,
)

ALGOS = tuple(ALGORITHMS)
PPO_DEFAULTS = defaults(PPOSection)
SAC_DEFAULTS = defaults(SACSection)
POLICY_DEFAULTS = defaults(PolicySection)
NORMALIZE_DEFAULTS = defaults(NormalizeSection)
PRETRAIN_DEFAULTS = defaults(PretrainSection)
SELECTION_DEFAULTS = defaults(SelectionSection)
STAGE_DEFAULTS = defaults(StageSection)

#: Stage keys that only decide which weights a finished stage hands on and how they are scored:
#: ``curriculum --reselect`` may change them on a trained stage (everything else must match).
SELECTION_KEYS = ("select", "selection", "eval_episodes")
NESTED_SCHEMAS = {key: schema(section) for key, section in SECTIONS.items()}
STAGE_SCHEMA = schema(StageSection)
TOP_KEYS = ("run", "defaults", "stages")
NAME_RE = re.compile(r"[A-Za-z0-9][A-Za-z0-9_-]*")
_teacher_problem = C.teacher  # pretrain.teacher: a mapping of ScriptedGrasp options

__all__ = [
    "ACTIVATIONS", "ALGOS", "CONFIGS_DIR", "NESTED_SCHEMAS", "NORMALIZE_DEFAULTS", "PAPER_ROLLOUT_STEPS",
    "POLICY_DEFAULTS", "PPO_DEFAULTS", "PRETRAIN_DEFAULTS", "SAC_DEFAULTS", "SELECTIONS", "STAGE_DEFAULTS",
    "SELECTION_DEFAULTS", "STAGE_SCHEMA", "VEC_ENVS", "ConfigError", "Curriculum", "Stage", "deep_merge",
    "load_config", "make_stage", "selection_task", "shipped_configs", "stage_yaml",
]


class ConfigError(Exception):
    """A config problem, already phrased as one line ``file: key: problem``."""


def _registered_tasks() -> dict[str, type]:
    import rs_panda_grasp  # noqa: F401  (registers the tasks)
    from rs_panda_grasp.tasks import registered_tasks

    return registered_tasks()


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

    @property
    def settings(self) -> StageSection:
        """The stage's keys, typed (nested sections stay mappings: see :meth:`section`)."""
        return StageSection(**self.config)

    def section(self, key: str) -> Any:
        """A nested section (ppo, sac, policy, normalize, pretrain, selection) as its typed dataclass."""
        return SECTIONS[key](**self.config[key])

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


def _check_keys(where: str, mapping: Mapping[str, Any], schema: Mapping[str, Any], fail: Callable[[str, str], None]) -> None:
    for key, value in mapping.items():
        if key not in schema:
            fail(f"{where}{key}", f"unknown key; valid keys: {', '.join(schema)}")
        problem = C.type_problem(value, schema[key])
        if problem:
            fail(f"{where}{key}", problem)
        if key in NESTED_SCHEMAS:
            _check_keys(f"{where}{key}.", value, NESTED_SCHEMAS[key], fail)


def check_env_options(env: str, options: Mapping[str, Any]) -> str | None:
    """Build the env once (and close it): the constructor rejects unknown or bad options. Returns the
    first line of its complaint, or ``None`` if the options are good."""
    from rs_panda_grasp.gym_env import GraspGymEnv

    try:
        GraspGymEnv(task=env, **options).close()
    except (TypeError, ValueError, AssertionError) as exc:
        return str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    return None


def selection_task(stage_config: Mapping[str, Any]) -> dict[str, Any]:
    """The stage's resolved config with the task ``select: best`` scores on: the selection section's
    env (or the stage's) and its env_options merged over the stage's."""
    selection = stage_config["selection"]
    return {**stage_config, "env": selection["env"] or stage_config["env"],
            "env_options": deep_merge(stage_config["env_options"], selection["env_options"])}


def _resolve(defaults: Mapping[str, Any], stage_raw: Mapping[str, Any], where: str, fail: Callable[[str, str], None]) -> dict[str, Any]:
    """Built-in defaults, then the file's defaults, then the stage; keys in schema order (as in stage.yaml)."""
    merged = deep_merge(deep_merge(STAGE_DEFAULTS, defaults), stage_raw)
    cfg = {key: merged[key] for key in STAGE_SCHEMA if key in merged}
    options = cfg["env_options"]
    if "reward" in options and not isinstance(options["reward"], dict):
        fail(f"{where}.env_options.reward", C.type_problem(options["reward"], C.mapping) or "")
    options["reward"] = {**BASELINE_WEIGHTS, **options.get("reward", {})}
    return cfg


def load_config(path: str | Path, *, check_envs: bool = True, check_checkpoints: bool = True, check_device: bool = True) -> Curriculum:
    """Read and validate a curriculum file; raise :class:`ConfigError` on the first problem.

    ``check_envs`` builds each distinct (env, env_options) once so that a bad option fails here
    rather than after hours of earlier stages; ``check_checkpoints`` requires every ``start_from``
    path to hold a loadable checkpoint now; ``check_device`` that each stage's torch device exists here
    (False where another machine trains: a sweep on a cluster).
    """
    path = Path(path)

    def fail(key: str, problem: str) -> None:
        raise ConfigError(f"{path}: {key}: {problem}")

    if path.is_dir():
        fail("(file)", "a folder, not a config file")
    if not path.is_file():
        fail("(file)", "no such config file")
    try:
        raw = yaml.load(path.read_text(encoding="utf-8"), Loader=C.UniqueKeyLoader)
    except UnicodeDecodeError as exc:
        fail("(file)", f"not UTF-8 text ({exc.reason} at byte {exc.start})")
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
        fail("defaults", C.type_problem(defaults, C.mapping) or "")
    if "name" in defaults:
        fail("defaults.name", "a stage name cannot have a default")
    _check_keys("defaults.", defaults, STAGE_SCHEMA, fail)
    stages_raw = raw.get("stages")
    if not isinstance(stages_raw, list) or not stages_raw:
        fail("stages", "expected a non-empty list of stages")

    tasks = _registered_tasks() if check_envs else {}
    checked_envs: set[str] = set()

    def check_task(prefix: str, env: str, options: Mapping[str, Any], stage_raw: Mapping[str, Any] | None = None) -> None:
        """``prefix``env is a registered task that builds with these options (each pair built once). A fault
        the stage (``stage_raw``) inherits from ``defaults`` unchanged is reported as the defaults'."""
        own = stage_raw if stage_raw is not None else {}
        if env not in tasks:
            where = "defaults." if stage_raw is not None and "env" not in own and "env" in defaults else prefix
            fail(f"{where}env", f"unknown env {env!r}; registered tasks: {', '.join(sorted(tasks))}{PLUGIN_HINT}")
        key = repr((env, sorted(options.items(), key=lambda kv: kv[0])))
        if key not in checked_envs:
            problem = check_env_options(env, options)
            if problem:
                if stage_raw is not None and defaults.get("env_options") and "env" not in own:
                    alone = _resolve(defaults, {}, "defaults", fail)
                    if check_env_options(alone["env"], alone["env_options"]) == problem:
                        prefix = "defaults."
                fail(f"{prefix}env_options", problem)
            checked_envs.add(key)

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
        if (unread := "sac" if cfg["algo"] == "ppo" else "ppo") in stage_raw:  # defaults may hold both, for mixed runs
            fail(f"{where}.{unread}", f"a {cfg['algo']} stage does not read it; its settings go under {cfg['algo']}:")
        if check_envs:
            check_task(f"{where}.", cfg["env"], cfg["env_options"], stage_raw)
        if check_device and (problem := C.device_problem(cfg["device"])):
            fail("defaults.device" if "device" not in stage_raw else f"{where}.device", problem)
        if cfg["selection"] != SELECTION_DEFAULTS and cfg["select"] != "best":
            fail(f"{where}.selection", f"used only with select: best (this stage selects {cfg['select']!r})")
        if cfg["select"] == "best" and not cfg["selection"].get("episodes") and cfg["eval_episodes"] < 1:
            fail(f"{where}.eval_episodes", "select: best scores each checkpoint on eval_episodes episodes: give >= 1 (or selection.episodes)")
        if check_envs and cfg["selection"] != SELECTION_DEFAULTS:
            scored = selection_task(cfg)
            check_task(f"{where}.selection.", scored["env"], scored["env_options"])
        if cfg["algo"] == "ppo" and cfg["ppo"]["batch_size"] > Stage(i, cfg, None, None).n_steps() * cfg["n_envs"]:
            fail(f"{where}.ppo.batch_size", "larger than one rollout (n_steps * n_envs)")
        if cfg["algo"] == "sac":
            _check_sac_pretrain(where, cfg, fail)
        elif cfg["pretrain"]["critic_updates"] > 0:
            fail(f"{where}.pretrain.critic_updates", "SAC stages only (a PPO stage fits its critic by pretrain.value_epochs)")
        if cfg["algo"] == "ppo" and cfg["pretrain"]["workers"] > 1 and squash_mode(cfg["policy"]) == "atanh":
            fail(f"{where}.pretrain.workers", "more than 1 needs policy.squash env or false (the squashed policy samples through SB3 alone)")
        if cfg["pretrain"]["mean_rounds"] > cfg["pretrain"]["rounds"]:
            fail(f"{where}.pretrain.mean_rounds", f"more than the stage's {cfg['pretrain']['rounds']} rounds")
        if uses_sbx(cfg) and cfg["sac"]["target_update_interval"] != 1:
            fail(f"{where}.sac.target_update_interval", "must be 1 with backend sbx (it updates the targets every step)")
        start_stage, start_path = None, None
        start = cfg["start_from"]
        if start is not None:
            earlier = {s.name: s for s in stages}
            if start in earlier:
                start_stage = start
                if earlier[start].algo != cfg["algo"]:
                    fail(f"{where}.start_from", f"stage {start!r} trained {earlier[start].algo}, this stage uses {cfg['algo']}")
                elif sac_backend(earlier[start].config) != sac_backend(cfg):
                    fail(f"{where}.start_from", f"stage {start!r} trained sac on {sac_backend(earlier[start].config)}, "
                         f"this stage uses sac.backend {sac_backend(cfg)}")
                elif mismatch := policy_mismatch(earlier[start].config.get("policy", {}), cfg["policy"], cfg["algo"]):
                    fail(f"{where}.policy", f"{mismatch} in stage {start!r}, which it starts from: {WARM_START_NOTE}")
            elif start == name or any(s.get("name") == start for s in stages_raw[i:] if isinstance(s, dict)):
                fail(f"{where}.start_from", f"stage {start!r} does not come before this stage")
            elif check_checkpoints:
                start_path = Path(start)
                problem = _checkpoint_problem(start_path, cfg["algo"], sac_backend(cfg), cfg["policy"])
                if problem:
                    fail(f"{where}.{'policy' if problem.startswith('policy: ') else 'start_from'}", problem.removeprefix("policy: "))
                # resolved for loading; stage.yaml keeps the path as written, so that a shipped run
                # (runs/recommended/base) means the same in any clone of the repository
                start_path = start_path.resolve()
            else:
                start_path = Path(start)
        stages.append(Stage(i, cfg, start_stage, start_path))
    return Curriculum(path=path, run=run, stages=stages)


def _check_sac_pretrain(where: str, cfg: Mapping[str, Any], fail: Callable[[str, str], None]) -> None:
    """A SAC stage's pretraining collects in the training process, and its buffer must hold the demonstrations."""
    from rs_panda_grasp.tasks.options import PAPER_HORIZON  # robosuite's import, only for a SAC stage

    pre = cfg["pretrain"]
    if pre["rounds"] == 0:
        return
    if pre["workers"] > 1:
        fail(f"{where}.pretrain.workers", "more than 1 is for PPO stages (a SAC stage's actor acts in the training process)")
    if pre["revisit_failures"] > 0:
        fail(f"{where}.pretrain.revisit_failures", "PPO stages only (a SAC stage's pretraining does not revisit starts)")
    horizon = int(cfg["env_options"].get("horizon", PAPER_HORIZON))
    demonstrated = pre["rounds"] * pre["episodes_per_round"] * horizon
    if demonstrated > cfg["sac"]["buffer_size"]:
        fail(f"{where}.sac.buffer_size", f"{cfg['sac']['buffer_size']:,} cannot hold pretraining's {demonstrated:,} transitions "
             f"({pre['rounds']} rounds x {pre['episodes_per_round']} episodes x {horizon} steps)")


def _checkpoint_problem(path: Path, algo: str, backend: str | None = None, policy: Mapping[str, Any] | None = None) -> str | None:
    """Why ``path`` is not a loadable checkpoint for ``algo`` (and SAC ``backend``, and networks as ``policy``'s; None if it is)."""
    from rs_panda_grasp.training.checkpoints import CheckpointError, resolve_checkpoint

    if not path.exists():
        return f"{str(path)!r} is neither an earlier stage nor an existing checkpoint"
    try:
        ckpt = resolve_checkpoint(path)
    except CheckpointError as exc:
        return str(exc)
    trained = ckpt.stage_config.get("algo")
    if trained != algo:
        return f"checkpoint {str(path)!r} was trained with {trained}, this stage uses {algo}"
    if backend is not None and sac_backend(ckpt.stage_config) != backend:
        return f"checkpoint {str(path)!r} was trained with sac on {sac_backend(ckpt.stage_config)}, this stage uses sac.backend {backend}"
    mismatch = policy and policy_mismatch(ckpt.stage_config.get("policy") or {}, policy, algo)
    return f"policy: {mismatch} in the checkpoint {str(path)!r}, which it starts from: {WARM_START_NOTE}" if mismatch else None


#: Where the shipped configs live: configs/ beside the package.
CONFIGS_DIR = Path(__file__).resolve().parents[2] / "configs"


def shipped_configs() -> list[Path]:
    """The configs that come with the repository: every configs/**/*.yaml, top folder first, then
    each subfolder (configs/practical/, configs/table3/, ...) in name order."""
    return sorted(CONFIGS_DIR.rglob("*.yaml"), key=lambda p: (len(p.relative_to(CONFIGS_DIR).parts), p.relative_to(CONFIGS_DIR).parts))


def stage_yaml(stage: Stage) -> str:
    """The resolved stage config as YAML (stage.yaml): its position in the run, then every key in schema order."""
    return yaml.safe_dump({"index": stage.index, **stage.config}, sort_keys=False, default_flow_style=None)


def make_stage(overrides: Mapping[str, Any], name: str = "stage") -> Stage:
    """A stage from keyword overrides of the defaults, its keys and values checked as a config file's (not the checks across stages and sections that load_config adds); for benchmarks and tests."""

    def fail(key: str, problem: str) -> None:
        raise ConfigError(f"(make_stage): {key}: {problem}")

    raw = {"name": name, "timesteps": 1, **overrides}
    _check_keys("", raw, STAGE_SCHEMA, fail)
    return Stage(0, _resolve({}, raw, "", fail), None, None)
