"""Every key a curriculum stage can set: its default, its check and its doc, in one place each.

A section is a dataclass whose fields are made by :func:`option`; :func:`defaults` and
:func:`schema` read them back as the mappings that config loading merges and checks. Field order
is the key order of ``stage.yaml``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from rs_panda_grasp.training import checks as C
from rs_panda_grasp.training.algorithms import ACTIVATIONS, ALGORITHMS, DEFAULT_SAC_BACKEND, SAC_BACKENDS

VEC_ENVS = ("dummy", "subproc")
SELECTIONS = ("last", "best")
#: The paper's PPO rollout: 3 episodes of 600 steps, summed over all envs.
PAPER_ROLLOUT_STEPS = 1800
#: A required key (no default): it must be set by the stage or the file's defaults.
REQUIRED = object()


def option(default: Any, check: C.Check, doc: str) -> Any:
    """A config key: ``default`` (copied for each use when mutable), ``check`` and ``doc``."""
    metadata = {"check": check, "doc": doc}
    if default is REQUIRED:
        return field(default=None, metadata={**metadata, "required": True})
    if isinstance(default, (dict, list)):
        return field(default_factory=lambda: _copy(default), metadata=metadata)
    return field(default=default, metadata=metadata)


def _copy(value: Any) -> Any:
    import copy

    return copy.deepcopy(value)


def defaults(section: type) -> dict[str, Any]:
    """The section's defaults as a mapping (required keys left out)."""
    out = {}
    for f in dataclasses.fields(section):
        if f.metadata.get("required"):
            continue
        out[f.name] = f.default_factory() if f.default_factory is not dataclasses.MISSING else f.default
    return out


def schema(section: type) -> dict[str, C.Check]:
    """The section's key -> check mapping, in field order."""
    return {f.name: f.metadata["check"] for f in dataclasses.fields(section)}


def docs(section: type) -> dict[str, str]:
    """The section's key -> one-line doc mapping."""
    return {f.name: f.metadata["doc"] for f in dataclasses.fields(section)}


@dataclass(frozen=True)
class PPOSection:
    """Table 4 of the paper. n_steps None means round(rollout_steps / n_envs), so that one rollout is
    3 episodes' worth of steps whatever n_envs is (16 envs: 112 steps each, 1,792 in all; 8 envs:
    225, 1,800). "60 minibatch updates per PPO update" maps to n_epochs: a ~1,800-step rollout in
    batches of 512 gives ceil(1800 / 512) = 4 minibatches per epoch (SB3 keeps the truncated last
    one, ~260 samples), and 15 epochs x 4 = 60 gradient steps per rollout."""

    learning_rate: float = option(3.0e-4, C.positive(), "Adam's step size")
    learning_rate_final: float | None = option(None, C.optional(C.positive()), "null: a constant step size; a number: "
                                               "annealed linearly from learning_rate to it over the stage's timesteps "
                                               "(CleanRL's anneal_lr), so the last rollouts move the weights least")
    rollout_steps: int = option(PAPER_ROLLOUT_STEPS, C.integer(2), "steps per rollout, summed over all envs")
    n_steps: int | None = option(None, C.optional(C.integer(1)), "steps per env per rollout (null: rollout_steps / n_envs)")
    batch_size: int = option(512, C.integer(2), "minibatch size")
    n_epochs: int = option(15, C.integer(1), "passes over each rollout")
    gamma: float = option(0.99, C.fraction, "discount")
    gae_lambda: float = option(0.95, C.fraction, "GAE's lambda")
    clip_range: float = option(0.2, C.positive(), "PPO's ratio clip")
    clip_range_vf: float | None = option(None, C.optional(C.positive()), "value clip (null: none)")
    normalize_advantage: bool = option(True, C.boolean, "normalise advantages per minibatch")
    ent_coef: float = option(1.0e-4, C.number(0.0), "entropy bonus")
    vf_coef: float = option(0.5, C.number(0.0), "value loss weight")
    max_grad_norm: float = option(0.5, C.positive(), "gradient clip")
    target_kl: float | None = option(None, C.optional(C.positive()), "stop an update's epochs past this KL (null: never)")


@dataclass(frozen=True)
class SACSection:
    """Table 4: replay buffer 1e5, target entropy -8 = -dim(A), batch 512, lr 3e-4; one gradient step
    per environment step (gradient_steps -1 = as many as steps collected across envs)."""

    learning_rate: float = option(3.0e-4, C.positive(), "Adam's step size")
    buffer_size: int = option(100_000, C.integer(1), "replay buffer size")
    learning_starts: int = option(10_000, C.integer(0), "steps before the first update")
    batch_size: int = option(512, C.integer(1), "minibatch size")
    tau: float = option(0.005, C.fraction, "target network averaging")
    gamma: float = option(0.99, C.fraction, "discount")
    train_freq: int = option(1, C.integer(1), "steps between updates")
    gradient_steps: int = option(-1, C.integer(-1), "gradient steps per update (-1: one per step collected)")
    ent_coef: Any = option("auto", C.auto_or_positive, "entropy coefficient: auto, auto_<initial> or a number")
    target_entropy: Any = option(-8.0, C.auto_or_number, "target entropy (auto: -dim(A))")
    target_update_interval: int = option(1, C.integer(1), "updates between target updates")
    backend: str = option(DEFAULT_SAC_BACKEND, C.choice(SAC_BACKENDS), "sb3: stable-baselines3's SAC (torch); sbx: SBX's SAC (JAX, "
                          "1.6-2.9x SB3's training rate here, docs/speed.md; the sbx extra; see training/sac_sbx.py)")


@dataclass(frozen=True)
class PolicySection:
    """Networks and the action distribution."""

    pi: list = option([64, 64], C.layers, "actor hidden layers")
    vf: list = option([128, 128], C.layers, "PPO critic hidden layers")
    qf: list = option([128, 128], C.layers, "SAC critic hidden layers")
    activation: str = option("relu", C.choice(tuple(ACTIVATIONS)), "hidden activation")
    squash: Any = option(True, C.squash, "PPO: true = tanh-squashed Gaussian, log-probs of stored actions through atanh "
                         "(SB3's squashed distribution); env = the same policy, pre-tanh sample stored and tanh applied "
                         "on the way to the env (exact PPO ratio, no atanh; training/policy.py TanhActions); false = "
                         "SB3's clipped Gaussian")
    mean_bound: float | None = option(None, C.optional(C.positive()), "soft bound b of the Gaussian mean before the tanh, "
                                      "m -> b tanh(m / b) (null: none; see TanhGaussianActorCriticPolicy)")
    log_std_init: float = option(0.0, C.number(), "initial log standard deviation")
    ortho_init: bool = option(True, C.boolean, "orthogonal initialisation (SB3)")


@dataclass(frozen=True)
class NormalizeSection:
    """VecNormalize settings."""

    obs: bool = option(True, C.boolean, "normalise observations")
    reward: bool = option(False, C.boolean, "normalise rewards")
    clip_obs: float = option(10.0, C.positive(), "clip normalised observations")
    clip_reward: float = option(10.0, C.positive(), "clip normalised rewards")
    update: bool = option(True, C.boolean, "false: freeze the observation statistics (e.g. those pretraining set)")


@dataclass(frozen=True)
class PretrainSection:
    """Demonstration initialisation (training/pretrain.py): rounds 0 = off (the paper's random start).
    With rounds > 0 a PPO stage that starts from scratch first clones the scripted grasp by DAgger
    (round 0 the script acts, later rounds the policy, sampling with exp(log_std)), then fits the
    critic to returns; log_std also becomes PPO's initial exploration noise. A stage with start_from
    and rounds > 0 fine-tunes by DAgger: the warm-started policy acts from round 0, labelled by the
    teacher on the stage's own task, its observation statistics kept; then PPO. A SAC stage clones
    the same way (its actor's log std fit to log_std), and its replay buffer keeps every transition
    of the rounds (training/pretrain_sac.py)."""

    rounds: int = option(0, C.integer(0), "DAgger rounds (0: no pretraining)")
    episodes_per_round: int = option(100, C.integer(1), "episodes collected per round")
    epochs: int = option(15, C.integer(1), "actor regression epochs per round")
    batch_size: int = option(2048, C.integer(1), "regression minibatch size")
    learning_rate: float = option(1.0e-3, C.positive(), "regression step size")
    log_std: float = option(-1.5, C.number(), "the actor's log std while sampling (and PPO's initial one)")
    mean_rounds: int = option(0, C.integer(0), "the last N rounds the policy acts with its mean (as evaluation "
                              "runs it) instead of sampling, so DAgger labels the states the deterministic policy "
                              "visits, among them those it stalls in, which the sampling noise moves it out of")
    revisit_failures: int = option(0, C.integer(0), "each round the policy acts, up to N more episodes restarted from "
                                   "the starts of earlier rounds' episodes that did not lift (the latest first; a start "
                                   "leaves the list once an episode from it lifts), so DAgger labels the hard starts' "
                                   "states more often; the fresh episodes' seeds are those of revisit_failures 0")
    value_epochs: int = option(20, C.integer(0), "PPO: critic regression epochs")
    critic_updates: int = option(0, C.integer(0), "SAC: SAC updates of the critics alone on the replay buffer the "
                                 "demonstrations filled, the actor and entropy coefficient put back after each, before "
                                 "SAC trains (training/pretrain_sac.py); PPO stages fit their critic by value_epochs")
    workers: int = option(1, C.integer(1), "processes collecting the episodes. 1: in the training process, one torch "
                          "generator for the whole stage (as every shipped run). 2+: each episode draws its actions "
                          "from a generator seeded by its own seed, so any worker count gives the same dataset "
                          "(not the same as 1); the plain Gaussian policies only (policy.squash env or false)")
    teacher: dict = option({}, C.teacher, "options of the scripted teacher (rs_panda_grasp.scripted.ScriptedGrasp fields), "
                           "e.g. {limit_push: 4.0} for a teacher that keeps the joints out of the limit band")


@dataclass(frozen=True)
class SelectionSection:
    """Where ``select: best`` scores each checkpoint (training/selection.py). By default on the stage's
    own task for ``eval_episodes`` episodes; a harder task and more episodes tell bad candidates
    from good (measured: 30 episodes of the any-object scene scored most of a base's checkpoints
    30/30, while on the 6 cm cube over R the same checkpoints ranged 84-98 of 100), though 100
    episodes cannot rank the good ones among themselves (docs/measurements.md)."""

    episodes: int | None = option(None, C.optional(C.integer(1)), "null: eval_episodes | deterministic episodes per candidate")
    env: str | None = option(None, C.optional(C.string), "null: the stage's env | the task to score on")
    env_options: dict = option({}, C.mapping, "task options merged over the stage's env_options, "
                               "e.g. {object_xy_range: [0.08, 0.08]}")


#: Nested sections of a stage, by key.
SECTIONS: dict[str, type] = {
    "ppo": PPOSection,
    "sac": SACSection,
    "policy": PolicySection,
    "normalize": NormalizeSection,
    "pretrain": PretrainSection,
    "selection": SelectionSection,
}


@dataclass(frozen=True)
class StageSection:
    """One stage's keys (nested sections are mappings, checked key by key against their section)."""

    name: str = option(REQUIRED, C.string, "folder runs/<run>/<name>/: letters, digits, _ and -")
    env: str = option("PandaGraspCube", C.string, "a registered PandaGraspEnv task")
    env_options: dict = option({}, C.mapping, "task options (docs/tasks.md); reward starts from the paper's weights")
    algo: str = option("ppo", C.choice(tuple(ALGORITHMS)), "ppo | sac")
    timesteps: int = option(None, C.integer(1), "learning steps of the stage (required)")
    seed: int = option(0, C.integer(0), "seed of the model and of the training envs")
    start_from: str | None = option(None, C.optional(C.string), "null (scratch) | an earlier stage's name | a checkpoint path")
    vec_env: str = option("dummy", C.choice(VEC_ENVS), "dummy (one process) | subproc (one worker per env)")
    # Measured (bench_train, PPO steps per CPU-second of the training process, this 2-core machine):
    # 8 envs 2,135, 12 envs 2,311, 16 envs 2,394-2,494; SubprocVecEnv loses here (docs/facts.md).
    n_envs: int = option(16, C.integer(1), "parallel training envs")
    device: str = option("cpu", C.torch_device, "torch device: cpu | auto (CUDA when there is one) | cuda[:N] | mps; one this machine lacks is refused")
    torch_threads: int = option(1, C.integer(1), "torch threads")
    checkpoint_every: int = option(250_000, C.integer(1), "timesteps between checkpoints")
    log_every: int = option(PAPER_ROLLOUT_STEPS, C.integer(1), "timesteps between learning-curve rows")
    eval_episodes: int = option(10, C.integer(0), "deterministic episodes after the stage")
    scripted_start_final: float | None = option(None, C.optional(C.probability), "null | p: anneal env_options.scripted_start "
                                                "linearly to p over the stage (reverse curriculum handing over to q0 starts)")
    save_replay_buffer: bool = option(True, C.boolean, "SAC: keep the buffer with the latest checkpoint (for resume)")
    select: str = option("last", C.choice(SELECTIONS), "last | best: final/ holds the last weights, or the checkpoint "
                         "(or last weights) with the best deterministic evaluation")
    showcase: bool = option(False, C.boolean, "true: after the stage, curve.png and video.mp4 beside eval.json")
    ppo: dict = option(defaults(PPOSection), C.mapping, "PPO hyperparameters (PPOSection)")
    sac: dict = option(defaults(SACSection), C.mapping, "SAC hyperparameters (SACSection)")
    policy: dict = option(defaults(PolicySection), C.mapping, "networks and distribution (PolicySection)")
    normalize: dict = option(defaults(NormalizeSection), C.mapping, "observation/reward normalisation (NormalizeSection)")
    pretrain: dict = option(defaults(PretrainSection), C.mapping, "clone the scripted grasp before PPO (PretrainSection)")
    selection: dict = option(defaults(SelectionSection), C.mapping, "how select: best scores checkpoints (SelectionSection)")


def squash_mode(policy: dict[str, Any]) -> str:
    """A policy section's ``squash``: ``"atanh"`` (true), ``"env"`` (env) or ``"none"`` (false)."""
    squash = policy.get("squash", True)
    return "env" if squash == "env" else ("atanh" if squash else "none")


#: The policy keys a warm start must share with its start: the networks' shapes and what their outputs mean
#: (the weights are copied as they are; SAC has no ``squash`` choice).
WARM_START_POLICY_KEYS = {"ppo": ("pi", "vf", "activation", "squash"), "sac": ("pi", "qf", "activation")}
WARM_START_NOTE = "a warm start copies the networks as they are (copy its policy: section)"


def policy_mismatch(start_policy: Mapping[str, Any], policy: Mapping[str, Any], algo: str) -> str | None:
    """What of ``policy`` differs from the policy section a warm start's weights were trained with (None: nothing)."""

    def same(key: str) -> bool:
        if key == "squash":
            return squash_mode(dict(start_policy)) == squash_mode(dict(policy))
        return list(start_policy[key]) == list(policy[key]) if key in ("pi", "vf", "qf") else start_policy[key] == policy[key]

    keys = [k for k in WARM_START_POLICY_KEYS[algo] if k in start_policy and k in policy and not same(k)]
    if not keys:
        return None
    return ", ".join(f"{k} {policy[k]!r} against {start_policy[k]!r}" for k in keys)
