"""Training throughput of SB3 PPO and SAC on this machine, beside the env-only rate (a benchmark, not a test).

    python -m rs_panda_grasp.bench_train [--ppo-envs 8 16] [--sac-envs 4] [--subproc-envs 2 4]
                                         [--rollouts 4] [--sac-steps 3000] [--sac-options sb3 sbx ...] [--ppo-sbx]
                                         [--profile] [--json out.json]

Rows, all measured in this one run, on the default stage config (Table 4 hyperparameters):
* env only: one GraspGymEnv, random actions, one process (the bound for anything below);
* VecEnv only: n envs in a DummyVecEnv with EpisodeStats and VecNormalize, random actions;
* PPO training steps/s (DummyVecEnv, and SubprocVecEnv when asked), after one warm-up rollout;
* PPO's update alone (``model.train()`` on one rollout), and the ceiling it puts on PPO's rate;
* PPO with the clipped Gaussian instead of the tanh-squashed one (same n_envs as the first row);
* with ``--ppo-sbx``, SBX's PPO (JAX) at the same settings and its update alone (measured here only);
* SAC training steps/s after its replay buffer holds ``learning_starts`` steps, one row per
  implementation (``--sac-options``): ``sb3`` (stable-baselines3's SAC, as ``sac.backend: sb3``
  trains), ``sb3-fused`` (the same with fused Adam steps and one foreach call for the target
  update: fewer Python calls per update), ``sb3-compile`` (actor and critics through
  ``torch.compile``; the row says so if it fails, e.g. without a C compiler) and ``sbx`` (SBX's
  JAX SAC, as ``sac.backend: sbx`` trains; needs the ``sbx`` extra, the row says so if missing).
  The SB3 variants are measured here only; training uses ``sb3`` or ``sbx``.
* with ``--dagger-workers 1 2 ...``, DAgger (``pretrain``) at the recommended base stage's settings
  (any object on +-11 cm with 2% joint noise, its teacher, the 256-256 policy): env steps/s over two
  rounds of ``--dagger-episodes`` episodes (the teacher acts, then the policy), regression and worker
  start-up included, one row per ``pretrain.workers`` (wall-clock; CPU-s counts this process only).
Every row also shows its rate as a fraction of the env-only rate of the same run (``of env``).
``--profile`` prints where a short PPO run spends its time (cProfile), grouped by component.
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import time
from collections.abc import Callable
from typing import Any

import numpy as np
import torch as th

from rs_panda_grasp.training.config import make_stage
from rs_panda_grasp.training.envs import make_env, make_vec_env
from rs_panda_grasp.training.models import build_model


class Timer:
    """Wall and CPU time of this process over a block: the machine is shared, so CPU time is the steadier measure."""

    def __enter__(self) -> "Timer":
        self.wall, self.cpu = time.perf_counter(), time.process_time()
        return self

    def __exit__(self, *exc: object) -> None:
        self.wall, self.cpu = time.perf_counter() - self.wall, time.process_time() - self.cpu

    def rates(self, steps: int) -> tuple[float, float]:
        return steps / self.wall, steps / max(self.cpu, 1e-9)


def env_only_rate(steps: int) -> tuple[float, float]:
    """Steps/s of one env in this process, random actions, resets at the horizon."""
    env = make_env("PandaGraspCube", {})
    actions = np.random.default_rng(0).uniform(-1, 1, size=(1024, 8)).astype(np.float32)
    env.reset(seed=0)
    with Timer() as timer:
        for i in range(steps):
            _, _, terminated, truncated, _ = env.step(actions[i % 1024])
            if terminated or truncated:
                env.reset()
    env.close()
    return timer.rates(steps)


def vec_env_rate(n_envs: int, steps: int) -> tuple[float, float]:
    """Steps/s of the training VecEnv stack (DummyVecEnv + EpisodeStats + VecNormalize) with random actions."""
    from stable_baselines3.common.vec_env import VecNormalize

    venv = VecNormalize(make_vec_env(make_stage({"n_envs": n_envs})))
    venv.reset()
    actions = np.random.default_rng(0).uniform(-1, 1, size=(64, n_envs, 8)).astype(np.float32)
    n = max(1, steps // n_envs)
    with Timer() as timer:
        for i in range(n):
            venv.step(actions[i % 64])
    venv.close()
    return timer.rates(n * n_envs)


def training_rate(overrides: dict[str, Any], warmup: int, measured: int, prepare: Callable[[Any], None] | None = None) -> tuple[float, float]:
    """Training steps/s of the stage's algorithm: ``warmup`` steps untimed, then ``measured`` timed.

    ``prepare(model)`` changes the built model before the warm-up (the SB3 SAC variants).
    """
    stage = make_stage(overrides)
    th.set_num_threads(stage.settings.torch_threads)
    venv = make_vec_env(stage)
    model, _ = build_model(stage, venv)
    if prepare is not None:
        prepare(model)
    model.learn(warmup)
    start = model.num_timesteps
    with Timer() as timer:
        model.learn(measured, reset_num_timesteps=False)
    venv.close()
    return timer.rates(model.num_timesteps - start)


def ppo_update_seconds(n_envs: int, repeats: int = 3) -> float:
    """Wall seconds of one PPO update (``model.train()``) on one rollout of the default stage, best of ``repeats``.

    Beside the env-only rate this bounds PPO's rate whatever the VecEnv costs: with free stepping and
    free forward passes, PPO would run at env_time / (env_time + update_time) of env only.
    """
    stage = make_stage({"n_envs": n_envs})
    th.set_num_threads(stage.settings.torch_threads)
    venv = make_vec_env(stage)
    model, _ = build_model(stage, venv)
    model.learn(stage.n_steps() * n_envs)  # one rollout collected and trained on: the buffer is full
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        model.train()
        best = min(best, time.perf_counter() - t0)
    venv.close()
    return best


def _fused_adam(model: Any) -> None:
    """SB3 SAC with fused Adam steps (one kernel per optimizer, not per parameter)."""
    lr = model.lr_schedule(1.0)
    model.actor.optimizer = th.optim.Adam(model.actor.parameters(), lr=lr, fused=True)
    model.critic.optimizer = th.optim.Adam(model.critic.parameters(), lr=lr, fused=True)


def _foreach_polyak(params: Any, target_params: Any, tau: float) -> None:
    """SB3's polyak_update as one foreach call instead of two tensor ops per parameter."""
    params, target_params = list(params), list(target_params)
    if params:  # SAC also calls it on its (empty) batch-norm statistics
        with th.no_grad():
            th._foreach_lerp_(target_params, params, tau)


def _torch_compile(model: Any) -> None:
    """SB3 SAC's actor and critics through torch.compile (inductor; needs a C compiler on CPU)."""
    for module in (model.actor, model.critic, model.critic_target):
        module.forward = th.compile(module.forward)
    model.actor.action_log_prob = th.compile(model.actor.action_log_prob)


def update_ratio_label(n_envs: int, train_freq: int, gradient_steps: int) -> str:
    """The row's note on SAC's update ratio ("" at sac_base's: train_freq 1, gradient_steps -1).

    SB3 (and SBX, which shares its loop) calls train() every ``train_freq`` vec-env steps, i.e. after
    ``n_envs * train_freq`` env steps, and ``gradient_steps: -1`` means one update per env step collected,
    run together in that call: train_freq 8 on 4 envs keeps sac_base's ratio, 32 updates a call.
    """
    if (train_freq, gradient_steps) == (1, -1):
        return ""
    collected = n_envs * train_freq
    updates = collected if gradient_steps == -1 else gradient_steps
    if updates <= 0:
        return ", no updates"
    ratio = collected / updates
    label = ", one update per env step" if ratio == 1 else f", one update per {ratio:g} env steps"
    return label + (f", {updates} per call" if updates > 1 else "")


def sac_rows(option: str, n_envs: int, steps: int, train_freq: int = 1, gradient_steps: int = -1) -> tuple[str, tuple[float, float] | str]:
    """(row label, rates or why it could not run) of one SAC implementation; by default at sac_base's
    update ratio (``train_freq`` 1, ``gradient_steps`` -1: one gradient step per env step)."""
    ratio = {"learning_starts": 1000, "train_freq": train_freq, "gradient_steps": gradient_steps}
    sac: dict[str, Any] = {"algo": "sac", "n_envs": n_envs, "sac": ratio}
    warmup = 1200 + n_envs * train_freq  # past learning_starts: the first updates (torch.compile's and JAX's compilation) go untimed
    where = f"DummyVecEnv x{n_envs}" + update_ratio_label(n_envs, train_freq, gradient_steps)
    if option == "sb3":
        return f"SAC training (SB3), {where}", training_rate(sac, warmup, steps)
    if option == "sb3-fused":
        import stable_baselines3.sac.sac as sb3_sac

        original = sb3_sac.polyak_update
        sb3_sac.polyak_update = _foreach_polyak
        try:
            return f"SAC training (SB3, fused Adam + foreach), {where}", training_rate(sac, warmup, steps, _fused_adam)
        finally:
            sb3_sac.polyak_update = original
    if option == "sb3-compile":
        label = f"SAC training (SB3, torch.compile), {where}"
        try:
            return label, training_rate(sac, warmup, steps, _torch_compile)
        except Exception as exc:  # noqa: BLE001 -- inductor needs a working C compiler; report, do not crash the benchmark
            return label, f"torch.compile failed: {type(exc).__name__}: {str(exc).splitlines()[0][:120] if str(exc) else ''}"
    if option == "sbx":
        from rs_panda_grasp.training.sac_sbx import SBXMissing, import_sbx

        label = f"SAC training (SBX), {where}"
        try:
            import_sbx()
        except SBXMissing:
            return label, "not installed (pip install -e '.[sbx]')"
        return label, training_rate({**sac, "sac": {**sac["sac"], "backend": "sbx"}}, warmup, steps)
    raise ValueError(f"unknown SAC option {option!r}")


SAC_OPTIONS = ("sb3", "sb3-fused", "sb3-compile", "sbx")


def sbx_ppo_rates(n_envs: int, measured: int) -> tuple[tuple[float, float], float] | str:
    """SBX's PPO at the default stage's Table 4 settings and networks (its own diagonal Gaussian: SBX has
    no tanh-squashed PPO policy): (training rates, seconds of one update alone), or why it could not run.

    Measured here only, to see whether a jitted update is the lever for PPO's share of env only;
    training uses SB3's PPO.
    """
    from rs_panda_grasp.training.sac_sbx import SBXMissing, import_sbx

    try:
        sbx = import_sbx()
    except SBXMissing:
        return "not installed (pip install -e '.[sbx]')"
    stage = make_stage({"n_envs": n_envs})
    p, pol = stage.algo_params, stage.section("policy")
    venv = make_vec_env(stage)
    kwargs = {k: p[k] for k in ("learning_rate", "batch_size", "n_epochs", "gamma", "gae_lambda", "clip_range",
                                "normalize_advantage", "ent_coef", "vf_coef", "max_grad_norm")}
    model = sbx.PPO("MlpPolicy", venv, n_steps=stage.n_steps(), seed=0, verbose=0,
                    policy_kwargs={"net_arch": {"pi": list(pol.pi), "vf": list(pol.vf)}}, **kwargs)
    model.learn(stage.n_steps() * n_envs)  # one rollout and update: JAX compiles, the buffer is full
    update = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        model.train()
        update = min(update, time.perf_counter() - t0)
    with Timer() as timer:
        model.learn(measured, reset_num_timesteps=False)
    venv.close()
    return timer.rates(measured), update


#: The recommended base stage's DAgger (configs/recommended.yaml), one env per process.
DAGGER_STAGE = {
    "env": "PandaGraspAnyObject",
    "env_options": {"object_xy_range": [0.11, 0.11], "joint_noise": 0.02},
    "n_envs": 1,
    "policy": {"pi": [256, 256], "vf": [256, 256], "log_std_init": -1.5, "squash": "env"},
    "ppo": {"gae_lambda": 0.99},
    "pretrain": {"rounds": 2, "teacher": {"limit_push": 2.0, "descend_funnel": 4.0}},
}


def dagger_rate(workers: int, episodes: int) -> tuple[float, float]:
    """Env steps/s of ``pretrain`` (DAgger) at the recommended base stage's settings with ``workers`` processes."""
    from rs_panda_grasp.training.pretrain import pretrain

    pretrain_options = {**DAGGER_STAGE["pretrain"], "episodes_per_round": episodes, "workers": workers}
    stage = make_stage({**DAGGER_STAGE, "pretrain": pretrain_options})
    th.set_num_threads(stage.settings.torch_threads)
    venv = make_vec_env(stage)
    model, vecnorm = build_model(stage, venv)
    with Timer() as timer:
        result = pretrain(model, vecnorm, stage, log=lambda line: None)
    venv.close()
    return timer.rates(result.env_steps)


def profile_ppo(n_envs: int, steps: int) -> None:
    """cProfile a short PPO run; print cumulative time of the main components and the top functions."""
    stage = make_stage({"n_envs": n_envs})
    th.set_num_threads(1)
    venv = make_vec_env(stage)
    model, _ = build_model(stage, venv)
    model.learn(1800)
    prof = cProfile.Profile()
    t0 = time.perf_counter()
    prof.enable()
    model.learn(steps, reset_num_timesteps=False)
    prof.disable()
    wall = time.perf_counter() - t0
    stats = pstats.Stats(prof)
    cum = {f"{path}:{line}({fn})": v[3] for (path, line, fn), v in stats.stats.items()}
    own = {f"{path}:{line}({fn})": v[2] for (path, line, fn), v in stats.stats.items()}

    def cumulative(suffix: str) -> float:
        return max((t for k, t in cum.items() if k.endswith(suffix)), default=0.0)

    print(f"\ncProfile of PPO, {n_envs} envs, {steps} steps, {wall:.1f} s wall (profiling slows Python ~1.5-2x):")
    rows = [
        ("collect_rollouts (all of the stepping)", cumulative("(collect_rollouts)")),
        ("  env.step of the VecEnv stack", cumulative("vec_normalize.py:182(step_wait)") or cumulative("(step_wait)")),
        ("    PandaGraspEnv.step_vector", cumulative("(step_vector)")),
        ("  policy forward (policy(obs_tensor))", cumulative("policies.py:650(forward)") or cumulative("(forward)")),
        ("  rollout_buffer.add", cumulative("(add)")),
        ("  obs_as_tensor", cumulative("(obs_as_tensor)")),
        ("  callback.on_step", cumulative("callbacks.py:114(on_step)") or cumulative("(on_step)")),
        ("train (PPO update)", cumulative("ppo.py:169(train)") or cumulative("(train)")),
    ]
    for label, t in rows:
        if t:
            print(f"  {label:<50} {t:7.2f} s  {t / wall:5.1%}")
    print("  top 15 functions by own time:")
    for key, t in sorted(own.items(), key=lambda kv: -kv[1])[:15]:
        print(f"    {t:6.2f} s  {key[-90:]}")


def main(argv: list[str] | None = None) -> int:
    from rs_panda_grasp.files import atomic_write_json, output_file
    from rs_panda_grasp.policies import count_argument as count

    parser = argparse.ArgumentParser(prog="python -m rs_panda_grasp.bench_train", description=__doc__.split("\n\n")[0])
    parser.add_argument("--verbose", action="store_true", help="also show robosuite's start-up and controller-loading messages")
    parser.add_argument("--env-steps", type=count, default=6000, help="steps of the env-only and VecEnv-only rows (default %(default)s)")
    parser.add_argument("--ppo-envs", type=count, nargs="*", default=[8, 16], help="n_envs of the PPO rows, one row each (default %(default)s; none: no PPO rows)")
    parser.add_argument("--subproc-envs", type=count, nargs="*", default=[], help="n_envs of PPO rows on a SubprocVecEnv (default: none)")
    parser.add_argument("--sac-envs", type=count, nargs="*", default=[4], help="n_envs of the SAC rows (default %(default)s; none: no SAC rows)")
    parser.add_argument("--rollouts", type=count, default=4, help="timed PPO rollouts of 1,800 steps (default %(default)s)")
    parser.add_argument("--sac-steps", type=count, default=2000, help="timed SAC steps (default %(default)s)")
    parser.add_argument("--sac-options", nargs="*", default=list(SAC_OPTIONS), choices=SAC_OPTIONS,
                        help="SAC implementations to measure (default: all)")
    parser.add_argument("--sac-train-freq", type=count, default=1, help="SAC's train_freq (default: configs/sac_base.yaml's 1)")
    parser.add_argument("--sac-gradient-steps", type=int, default=-1,
                        help="SAC's gradient_steps (default: configs/sac_base.yaml's -1, one per env step collected)")
    parser.add_argument("--ppo-sbx", action="store_true", help="also measure SBX's PPO (JAX; the sbx extra)")
    parser.add_argument("--no-clip-row", action="store_true", help="skip the clipped-Gaussian PPO row")
    parser.add_argument("--dagger-workers", type=count, nargs="*", default=[],
                        help="also measure DAgger with these pretrain.workers (e.g. 1 2)")
    parser.add_argument("--dagger-episodes", type=count, default=60,
                        help="DAgger episodes per round (two rounds; fewer and the workers' start-up dominates)")
    parser.add_argument("--profile", action="store_true", help="also print where a short PPO run spends its time (cProfile)")
    parser.add_argument("--json", type=output_file, help="also write the rows here (checked before measuring)")
    args = parser.parse_args(argv)

    rows: list[dict[str, Any]] = []
    print(f"{'':<58} {'steps/s':>8} {'per CPU-s':>10} {'of env':>7}  (CPU-s: this process only)")

    def report(label: str, rates: tuple[float, float] | str) -> None:
        if isinstance(rates, str):  # the row could not be measured: say why
            rows.append({"row": label, "steps_per_s": None, "steps_per_cpu_s": None, "of_env_only": None, "error": rates})
            print(f"{label:<58} {rates}", flush=True)
            return
        env_rate = rows[0]["steps_per_s"] if rows else rates[0]
        ratio = rates[0] / env_rate
        rows.append({"row": label, "steps_per_s": round(rates[0], 1), "steps_per_cpu_s": round(rates[1], 1), "of_env_only": round(ratio, 4)})
        print(f"{label:<58} {rates[0]:8,.0f} {rates[1]:10,.0f} {ratio:7.1%}", flush=True)

    measured = 1800 * args.rollouts
    report("env only, one GraspGymEnv, random actions", env_only_rate(args.env_steps))
    for n in args.ppo_envs:
        report(f"VecEnv stack only, DummyVecEnv x{n}, random actions", vec_env_rate(n, args.env_steps))
    for n in args.ppo_envs:
        report(f"PPO training, DummyVecEnv x{n}, tanh-squashed", training_rate({"n_envs": n}, 1800, measured))
    if args.ppo_envs:
        n = args.ppo_envs[0]
        stage = make_stage({"n_envs": n})
        rollout = stage.n_steps() * n
        update = ppo_update_seconds(n)
        env_time = rollout / rows[0]["steps_per_s"]
        ceiling = env_time / (env_time + update)
        rows.append({"row": f"PPO update alone, one {rollout}-step rollout, DummyVecEnv x{n}", "update_seconds": round(update, 4),
                     "ceiling_of_env_only": round(ceiling, 4)})
        print(f"  PPO update alone: {update:.3f} s per {rollout}-step rollout against {env_time:.3f} s of env steps:"
              f" PPO <= {ceiling:.1%} of env only even with free VecEnv and forward passes", flush=True)
    if args.ppo_envs and not args.no_clip_row:
        n = args.ppo_envs[0]
        report(f"PPO training, DummyVecEnv x{n}, clipped Gaussian", training_rate({"n_envs": n, "policy": {"squash": False}}, 1800, measured))
    if args.ppo_envs and args.ppo_sbx:
        n = args.ppo_envs[0]
        label = f"PPO training (SBX, Gaussian), DummyVecEnv x{n}"
        measured_sbx = sbx_ppo_rates(n, measured)
        if isinstance(measured_sbx, str):
            report(label, measured_sbx)
        else:
            report(label, measured_sbx[0])
            rows[-1]["update_seconds"] = round(measured_sbx[1], 4)
            print(f"  SBX PPO update alone: {measured_sbx[1]:.3f} s per rollout", flush=True)
    for n in args.subproc_envs:
        report(f"PPO training, SubprocVecEnv x{n}, tanh-squashed", training_rate({"n_envs": n, "vec_env": "subproc"}, 1800, measured))
    for n in args.sac_envs:
        for option in args.sac_options:
            report(*sac_rows(option, n, args.sac_steps, args.sac_train_freq, args.sac_gradient_steps))
    for workers in args.dagger_workers:
        report(f"DAgger, recommended base stage, {workers} worker process{'es' if workers > 1 else ''}",
               dagger_rate(workers, args.dagger_episodes))
    if args.profile:
        profile_ppo(args.ppo_envs[0] if args.ppo_envs else 8, measured)
    if args.json:
        atomic_write_json(args.json, rows, make_parents=True)
    return 0


if __name__ == "__main__":  # SubprocVecEnv's forkserver workers re-import this module
    raise SystemExit(main())
