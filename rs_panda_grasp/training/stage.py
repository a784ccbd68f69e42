"""One curriculum stage: build envs, build or resume the model, learn with the callbacks, save, evaluate.

A stage's folder, ``runs/<run>/<stage>/``, ends up holding::

    stage.yaml                     the resolved stage config (env, env_options, algo, ...)
    environment.json               where it trained: commit, library versions, CPU; one entry per
                                   start or resume (rs_panda_grasp/provenance.py)
    progress.csv                   learning curve, one row per ``log_every`` steps (training/progress.py)
    tensorboard/                   SB3's logger in tensorboard format, plus our grasp/* scalars
    pretrain.json                  with pretrain.rounds > 0: the DAgger rounds (training/pretrain.py)
    pretrain_rounds/round_<r>/     DAgger (PPO's or SAC's) after its latest round, until step_0 exists (training/dagger_checkpoint.py)
    checkpoints/step_<N>/          model.zip, vecnormalize.pkl, checkpoint.json (+ replay_buffer.pkl, SAC)
    final/                         the same, at the end of the stage; with ``select: best``, a copy
                                   of the best-evaluated checkpoint (last/ then holds the last
                                   weights and selection.json every candidate's score)
    eval.json                      deterministic evaluation after the stage
    DONE                           written last
    previous_selection/            after ``curriculum --reselect``: the stage.yaml, eval.json and
                                   selection.json it replaced

Everything is written atomically (:mod:`rs_panda_grasp.files`): a checkpoint is complete or absent.
The order of events in :func:`run_stage`: build envs, build or load the model, learn with the
callbacks, save ``final/``, evaluate, write ``DONE``.
"""

from __future__ import annotations

import shutil
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import torch as th
from stable_baselines3.common.callbacks import BaseCallback, CallbackList
from stable_baselines3.common.logger import configure

from rs_panda_grasp.files import atomic_dir, atomic_write_json, atomic_write_text, folder_lock, remove_leftovers
from rs_panda_grasp.provenance import ENVIRONMENT_FILE, record_environment
from rs_panda_grasp.threads import single_blas_thread
from rs_panda_grasp.training import models
from rs_panda_grasp.training.callbacks import (
    Checkpointer,
    GracefulInterrupt,
    ProgressBar,
    ScriptedStartSchedule,
)
from rs_panda_grasp.training.checkpoints import (
    latest_checkpoint,
    load_policy,
    reselect_problem,
    resolve_checkpoint,
    save_checkpoint,
    step_folder,
)
from rs_panda_grasp.training.config import Stage, stage_yaml
from rs_panda_grasp.training.dagger_checkpoint import FOLDER as DAGGER_FOLDER
from rs_panda_grasp.training.divergence import (
    DivergenceGuard,
    diverged,
    non_finite_parameters,
)
from rs_panda_grasp.training.envs import make_vec_env
from rs_panda_grasp.training.evaluation import STAGE_EVAL_SEED_OFFSET, evaluate_model
from rs_panda_grasp.training.progress import LearningCurve, trim_csv
from rs_panda_grasp.training.selection import select_best


def planned_timesteps(stage: Stage) -> int:
    """Where the stage will stop: PPO learns in whole rollouts, so it rounds up to one."""
    s = stage.settings
    if stage.algo != "ppo":
        return s.timesteps
    rollout = stage.n_steps() * s.n_envs
    return -(-s.timesteps // rollout) * rollout


def run_stage(stage: Stage, stage_dir: Path, start: Path | None, progress: bool = True, log: Callable[[str], None] = print) -> dict[str, Any]:
    """Train the stage to its timesteps (resuming from its latest checkpoint if any), save, evaluate, mark DONE.

    Numpy's BLAS on one thread throughout: the scripted warm starts and DAgger's teacher then compute
    the same numbers on any machine (rs_panda_grasp/threads.py). The stage folder is locked throughout:
    a second process on the same stage is refused (``files.FolderBusy``) instead of racing this one.
    """
    stage_dir.mkdir(parents=True, exist_ok=True)
    with folder_lock(stage_dir), single_blas_thread():
        return _run_stage(stage, stage_dir, start, progress, log)


def _run_stage(stage: Stage, stage_dir: Path, start: Path | None, progress: bool, log: Callable[[str], None]) -> dict[str, Any]:
    cfg = stage.settings
    th.set_num_threads(cfg.torch_threads)
    remove_leftovers(stage_dir, stage_dir / "checkpoints")
    if not (stage_dir / "stage.yaml").exists():
        atomic_write_text(stage_dir / "stage.yaml", stage_yaml(stage))
    final = stage_dir / "final"
    if not (final / "model.zip").is_file():
        if not (cfg.select == "best" and (stage_dir / "last" / "model.zip").is_file()):
            train_until_final(stage, stage_dir, start, progress, log)
        if cfg.select == "best":
            select_best(stage, stage_dir, log)
    model, vecnorm, _ = load_policy(final, device=cfg.device)
    result = evaluate_model(model, vecnorm, stage.config, cfg.eval_episodes, seed=cfg.seed + STAGE_EVAL_SEED_OFFSET)
    result["num_timesteps"] = int(model.num_timesteps)
    atomic_write_json(stage_dir / "eval.json", result)
    atomic_write_text(stage_dir / "DONE", time.strftime("%Y-%m-%dT%H:%M:%S") + "\n")
    return result


def reselect_stage(stage: Stage, stage_dir: Path, log: Callable[[str], None] = print) -> dict[str, Any]:
    """Choose a finished stage's ``final/`` again, by the config's ``select: best`` and ``selection``.

    For a stage trained with another selection (or ``select: last``) whose checkpoints are kept:
    nothing is retrained. The stage's previous ``stage.yaml``, ``eval.json`` and ``selection.json``
    move to ``previous_selection/``; the last weights stay in ``last/`` (``final/`` itself, when the
    stage kept its last weights), so no weights are lost; then the usual selection and evaluation
    run and ``DONE`` is written again.
    """
    if not (stage_dir / "DONE").is_file():
        raise ValueError(reselect_problem(stage.settings.select, stage_dir))
    with folder_lock(stage_dir):
        _move_selection_aside(stage, stage_dir, log)
    return run_stage(stage, stage_dir, None, progress=False, log=log)


def _move_selection_aside(stage: Stage, stage_dir: Path, log: Callable[[str], None]) -> None:
    """Check that the (finished) stage can be reselected, and move its records to ``previous_selection/``."""
    problem = reselect_problem(stage.settings.select, stage_dir)
    if problem:
        raise ValueError(problem)
    last, final, previous = stage_dir / "last", stage_dir / "final", stage_dir / "previous_selection"

    def keep_records(tmp: Path) -> None:
        for name in ("stage.yaml", "eval.json", "selection.json"):
            if (stage_dir / name).is_file():
                shutil.copy2(stage_dir / name, tmp / name)

    atomic_dir(previous, keep_records)
    (stage_dir / "DONE").unlink()
    if (last / "model.zip").is_file():
        shutil.rmtree(final)
    else:
        final.rename(last)  # select: last: final/ was the last weights
    atomic_write_text(stage_dir / "stage.yaml", stage_yaml(stage))
    log(f"  reselecting {stage_dir} (previous records in {previous.name}/)")


def train_until_final(stage: Stage, stage_dir: Path, start: Path | None, progress: bool, log: Callable[[str], None]) -> None:
    """The learning part of :func:`run_stage`: resume or start, learn, write ``final/``."""
    cfg = stage.settings
    venv = make_vec_env(stage)
    try:
        resume = latest_checkpoint(stage_dir)
        if resume is not None:
            ckpt = resolve_checkpoint(resume)
            model, vecnorm = models.resume_model(stage, venv, ckpt)
            shutil.rmtree(stage_dir / DAGGER_FOLDER, ignore_errors=True)  # killed between step_0 and its removal
            trim_csv(stage_dir / "progress.csv", model.num_timesteps)
            log(f"  resuming from {resume.relative_to(stage_dir)} ({model.num_timesteps:,} of {cfg.timesteps:,} steps)")
            changed = record_environment(stage_dir, model.num_timesteps)
            if changed:
                log(f"  note: another software environment than the stage began in ({'; '.join(changed)}): "
                    "from here on it is not the run that environment would train")
            wall_offset = ckpt.wall_seconds
        else:
            for leftover in ("progress.csv", ENVIRONMENT_FILE):  # records of a run killed before its first checkpoint
                (stage_dir / leftover).unlink(missing_ok=True)
            record_environment(stage_dir, 0)
            ckpt = resolve_checkpoint(start) if start is not None else None
            model, vecnorm = models.build_model(stage, venv, ckpt)
            wall_offset = 0.0
            if stage.section("pretrain").rounds > 0:  # DAgger: cloning the script from scratch, or fine-tuning a warm start
                from rs_panda_grasp.training.pretrain import pretrain, write_result
                from rs_panda_grasp.training.pretrain_sac import pretrain_sac

                rounds_folder = stage_dir / DAGGER_FOLDER  # each round saved: a rerun after an interrupt goes on from the latest
                clone = pretrain if stage.algo == "ppo" else pretrain_sac
                result = clone(model, vecnorm, stage, log, warm=ckpt is not None, rounds_folder=rounds_folder)
                write_result(result, stage_dir / "pretrain.json")
                wall_offset = result.wall_seconds
                # step_0 holds the cloned policy (and SAC's buffer of demonstrations): resuming skips
                # pretraining and selection can pick it
                save_checkpoint(model, vecnorm, step_folder(stage_dir, 0), wall_offset, stage.algo == "sac" and cfg.save_replay_buffer)
                shutil.rmtree(rounds_folder, ignore_errors=True)  # step_0 supersedes the rounds
            cloned = stage.section("pretrain").rounds > 0
            origin = f"{ckpt.directory}{' after DAgger on it' if cloned else ''}" if ckpt else ("the cloned script" if cloned else "scratch")
            log(f"  starting from {origin}")
        if models.has_a_policy_from_the_start(stage, start):
            models.act_from_the_first_step(model)  # not SB3's uniform actions until learning_starts
        model.set_logger(configure(str(stage_dir / "tensorboard"), ["tensorboard"]))
        curve = LearningCurve(stage_dir / "progress.csv", cfg.log_every, wall_offset)
        keep_buffer = stage.algo == "sac" and cfg.save_replay_buffer
        checkpointer = Checkpointer(stage_dir, cfg.checkpoint_every, vecnorm, curve, keep_buffer)
        interrupt = GracefulInterrupt()
        callbacks: list[BaseCallback] = [interrupt, DivergenceGuard(stage_dir), curve, checkpointer]
        if cfg.scripted_start_final is not None:
            start_p = float(cfg.env_options.get("scripted_start", 0.0))
            callbacks.append(ScriptedStartSchedule(start_p, cfg.scripted_start_final, cfg.timesteps))
        if progress:
            callbacks.append(ProgressBar(planned_timesteps(stage), stage.name, curve))
        remaining = cfg.timesteps - model.num_timesteps
        if remaining > 0:
            try:
                model.learn(remaining, callback=CallbackList(callbacks), reset_num_timesteps=False, log_interval=1)
                if interrupt.requested:
                    raise KeyboardInterrupt  # stopped cleanly at a step: save below, then tell the CLI
            except KeyboardInterrupt:
                if not non_finite_parameters(model):
                    checkpointer.save_interrupted(stage.algo == "ppo")  # Ctrl-C: keep what was learned; rerunning resumes from here
                raise
            except ValueError as exc:
                # e.g. torch refusing a distribution built from NaN weights inside an update; what
                # makes it a divergence is the weights themselves, whatever the message says
                if not non_finite_parameters(model):
                    raise
                raise diverged(stage_dir, model) from exc  # save nothing from here
            finally:
                interrupt.restore()  # SB3 ends its callbacks only when learn returns: not on these raises
        wall = curve.wall_seconds if remaining > 0 else wall_offset
        save_checkpoint(model, vecnorm, stage_dir / ("last" if cfg.select == "best" else "final"), wall, keep_buffer)
    finally:
        venv.close()


