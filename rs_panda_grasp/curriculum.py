"""Run a curriculum: ``python -m rs_panda_grasp.curriculum CONFIG.yaml [--runs-dir runs]``.

The stages of the config run in order, each in ``<runs-dir>/<run>/<stage>/`` (layout in
:mod:`rs_panda_grasp.training.stage`), a stage with ``start_from`` warm-starting from that stage's
``final/`` or from a checkpoint path. Everything is validated before the first step: a bad config
prints one line ``file: key: problem`` and exits with status 2, writing nothing.

Rerunning the same command continues where the last run stopped: stages with ``DONE`` are
skipped, the unfinished stage resumes from its latest checkpoint. A stage folder whose
``stage.yaml`` differs from the config's stage is refused (exit 2) rather than mixed: pick another
``run`` name or remove that folder.
"""

from __future__ import annotations

import argparse
import re
import signal
import sys
import time
from pathlib import Path
from typing import Any

import yaml

from rs_panda_grasp.files import FolderBusy, output_folder, output_problem
from rs_panda_grasp.tasks.options import START_DISTRIBUTION_KEYS, randomises
from rs_panda_grasp.training.config import (
    CONFIGS_DIR,
    SELECTION_KEYS,
    STAGE_DEFAULTS,
    ConfigError,
    Curriculum,
    deep_merge,
    load_config,
    shipped_configs,
    stage_yaml,
)

USAGE_EXIT = 2


def _usage(parser: argparse.ArgumentParser) -> str:
    lines = [parser.format_usage().rstrip(), "", "shipped configs:"]
    paths = shipped_configs()
    names = [path.relative_to(CONFIGS_DIR).as_posix() for path in paths]
    width = max((len(name) for name in names), default=0)
    for path, name in zip(paths, names):
        first = next((ln.lstrip("# ").strip() for ln in path.read_text().splitlines() if ln.startswith("#")), "")
        lines.append(f"  configs/{name:<{width}} {first}")
    return "\n".join(lines)


def _same_start_form(stage_config: dict, cur: Curriculum) -> dict:
    """``start_from`` naming a checkpoint, resolved: an absolute path (older stage.yaml files) and the
    same path relative to the working directory are the same start."""
    start = stage_config.get("start_from")
    if start is not None and start not in {s.name for s in cur.stages}:
        stage_config = {**stage_config, "start_from": str(Path(start).resolve())}
    return stage_config


def check_existing_output(cur: Curriculum, runs_dir: Path, ignore: tuple[str, ...] = ()) -> None:
    """Refuse to continue a run whose finished or started stages were made by a different config
    (keys in ``ignore`` may differ: ``--reselect`` changes the selection keys only)."""
    for stage in cur.stages:
        problem = output_problem(runs_dir / cur.run / stage.name, folder=True)  # a file where a folder goes, /proc
        if problem:
            raise ConfigError(f"{cur.path}: stages[{stage.index}]: cannot write the stage's folder: {problem}")
        existing = runs_dir / cur.run / stage.name / "stage.yaml"
        if not existing.is_file():
            continue
        # a key added to the schema since that run, at its default, is no difference
        before = _same_start_form(deep_merge(STAGE_DEFAULTS, yaml.safe_load(existing.read_text())), cur)
        now = _same_start_form(yaml.safe_load(stage_yaml(stage)), cur)
        before, now = ({k: v for k, v in d.items() if k not in ignore} for d in (before, now))
        if before != now:
            keys = sorted(k for k in set(before) | set(now) if before.get(k) != now.get(k))
            fix = ("rerun with --reselect to choose its final/ again by the new selection, "
                   if not ignore and set(keys) <= set(SELECTION_KEYS) else "")
            raise ConfigError(
                f"{cur.path}: stages[{stage.index}]: differs from {existing} in {', '.join(keys)}; "
                f"{fix}use another run name (run:) or remove that folder"
            )


def check_start_stages(cur: Curriculum, runs_dir: Path) -> None:
    """Refuse, before anything runs, a stage whose ``start_from`` stage is left out (``--stages``) and not
    finished in this run folder: it would fail only when its turn came, after the earlier stages."""
    kept = {s.name for s in cur.stages}
    for stage in cur.stages:
        if stage.start_stage is None or stage.start_stage in kept:
            continue
        start = runs_dir / cur.run / stage.start_stage
        if (start / "final").is_dir():
            continue
        hint = ""
        unseeded = runs_dir / cur.run.rsplit("/seed_", 1)[0] / stage.start_stage
        if "/seed_" in cur.run and (unseeded / "final").is_dir():
            hint = f" ({unseeded} is the run without --seed: train seed 0 without --seed to start from it)"
        raise ConfigError(
            f"{cur.path}: stages[{stage.index}].start_from: stage {stage.start_stage!r} is not run here (--stages) "
            f"and {start} has no final/ policy; run that stage first{hint}"
        )


def with_start_stages(full: Curriculum, names: list[str]) -> list[str]:
    """``names`` and every stage of ``full`` they start from, directly or through another (config order)."""
    by_name = {s.name: s for s in full.stages}
    needed, todo = set(), list(names)
    while todo:
        name = todo.pop()
        if name in by_name and name not in needed:
            needed.add(name)
            if by_name[name].start_stage is not None:
                todo.append(by_name[name].start_stage)
    return [s.name for s in full.stages if s.name in needed]


def check_run_folder(full: Curriculum, seed: int | None, names: list[str] | None, runs_dir: Path, reselect: bool = False) -> Curriculum:
    """The stages to run (``select_stages``), after refusing a run folder they would mix with: a stage made by
    another config, among them and among the stages they start from (so ``--stages`` cannot train on a start stage
    the config no longer describes), and (unless ``reselect``) a left-out start stage with no final policy."""
    cur = select_stages(full, seed, names)
    checked = select_stages(full, seed, with_start_stages(full, names)) if names else cur
    check_existing_output(checked, runs_dir, ignore=SELECTION_KEYS if reselect else ())
    if not reselect:
        check_start_stages(cur, runs_dir)
    return cur


def run_curriculum(cur: Curriculum, runs_dir: Path, progress: bool = True) -> dict[str, dict]:
    """Run (or finish) every stage in order; returns each stage's evaluation."""
    from rs_panda_grasp.training.stage import (
        run_stage,  # heavy imports (torch, SB3) only once validated
    )

    run_dir = runs_dir / cur.run
    results: dict[str, dict] = {}
    for position, stage in enumerate(cur.stages, 1):  # --stages may have kept only some of the config's
        stage_dir = run_dir / stage.name
        s = stage.settings
        head = f"[{position}/{len(cur.stages)}] {stage.name}: {s.algo.upper()} on {s.env}, {s.timesteps:,} steps"
        if (stage_dir / "DONE").is_file():
            print(f"{head}: done, skipping", flush=True)
            if s.showcase and not (stage_dir / "video.mp4").is_file() and (stage_dir / "eval.json").is_file():
                import json  # a video that could not be made before (no GL then): try again

                for line in write_showcase(stage_dir, json.loads((stage_dir / "eval.json").read_text())):
                    print(f"  {line}", flush=True)
            continue
        print(head, flush=True)
        start = run_dir / stage.start_stage / "final" if stage.start_stage else stage.start_path
        t0 = time.perf_counter()
        result = run_stage(stage, stage_dir, start, progress=progress, log=lambda msg: print(msg, flush=True))
        results[stage.name] = result
        print(
            f"  done in {time.perf_counter() - t0:.0f} s: evaluation success {result['success_rate']:.0%} "
            f"over {result['episodes']} episodes, mean return {result['mean_return']:.1f}",
            flush=True,
        )
        if s.showcase:
            for line in write_showcase(stage_dir, result):
                print(f"  {line}", flush=True)
    return results


def write_showcase(stage_dir: Path, result: dict) -> list[str]:
    """``curve.png`` (success from the untrained policy through pretraining and PPO to the final
    evaluation, against env steps) and ``video.mp4`` (one evaluation episode); returns what was written."""
    import csv
    import json

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    written = []
    fig, ax = plt.subplots(figsize=(7, 3.8))
    offset = 0
    pretrain = stage_dir / "pretrain.json"
    if pretrain.is_file():
        info = json.loads(pretrain.read_text())
        total_episodes = sum(r["episodes"] for r in info["rounds"])
        per_episode = info["env_steps"] / max(total_episodes, 1)
        steps, xs, ys, labels = 0.0, [], [], []
        for r in info["rounds"]:  # each round's success at the env steps taken when it ended
            if r["round"] != "before":
                steps += r["episodes"] * per_episode
            xs.append(steps)
            ys.append(r["success_rate"])
            labels.append("untrained" if r["round"] == "before" else f"round {r['round']}" + (" (script)" if r["round"] == 0 else ""))
        ax.plot(xs, ys, "o-", label="DAgger rounds (script, then the policy, acting)")
        for x, y, label in zip(xs, ys, labels):
            ax.annotate(label, (x, y), textcoords="offset points", xytext=(3, -12), fontsize=7)
        offset = info["env_steps"]
    rows = []
    if (stage_dir / "progress.csv").is_file():
        with open(stage_dir / "progress.csv", newline="") as fh:
            rows = list(csv.DictReader(fh))
    if rows:
        ax.plot([offset + int(r["timesteps"]) for r in rows], [float(r["success_rate"]) for r in rows], label="PPO training episodes (stochastic)")
    ax.plot([offset + result.get("num_timesteps", 0)], [result["success_rate"]], "r*", markersize=12,
            label=f"final: {result['success_rate']:.0%} of {result['episodes']} deterministic episodes")
    ax.set_xlabel("env steps")
    ax.set_ylabel("success rate")
    ax.set_ylim(-0.03, 1.05)
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(stage_dir / "curve.png", dpi=100)
    plt.close(fig)
    written.append(f"wrote {stage_dir / 'curve.png'}")
    from rs_panda_grasp.policies import HELD_OUT_SEED, CheckpointPolicy
    from rs_panda_grasp.video import record

    policy = CheckpointPolicy(stage_dir / "final")
    options = policy.env_options
    try:
        video = record(policy.env_name, policy, stage_dir / "video.mp4", options, width=480, height=360, frame_skip=6, seed=HELD_OUT_SEED)
        written.append(f"wrote {stage_dir / 'video.mp4'} ({video['frames']} frames of one evaluation episode)")
    except RuntimeError as exc:  # no GL: say how to get it, keep the rest
        written.append(f"no video: {str(exc).splitlines()[0]} (rerun the same command once rendering works: it makes the video)")
    return written


def _selection_changed(stage: Any, stage_dir: Path) -> bool:
    """Whether the config chooses this finished stage's final/ differently from how it was chosen."""
    before = deep_merge(STAGE_DEFAULTS, yaml.safe_load((stage_dir / "stage.yaml").read_text()))
    now = yaml.safe_load(stage_yaml(stage))
    return any(before.get(k) != now.get(k) for k in SELECTION_KEYS)


def reselect(cur: Curriculum, runs_dir: Path) -> int:
    """``--reselect``: every stage of ``cur`` whose selection the config changed chooses its final/ again
    (training/stage.py's reselect_stage); a finished stage that started from a replaced final/ is named."""
    from rs_panda_grasp.training.stage import reselect_stage

    replaced: list[str] = []
    for stage in cur.stages:
        stage_dir = runs_dir / cur.run / stage.name
        if stage.settings.select == "best" and (stage_dir / "stage.yaml").is_file() and not _selection_changed(stage, stage_dir):
            print(f"  {stage.name}: selection unchanged, skipping", flush=True)
        else:
            try:
                result = reselect_stage(stage, stage_dir, log=lambda msg: print(msg, flush=True))
            except (ValueError, FolderBusy) as exc:
                print(exc, file=sys.stderr)
                return USAGE_EXIT
            print(f"  {stage.name}: evaluation success {result['success_rate']:.0%} over {result['episodes']} episodes", flush=True)
            replaced.append(stage.name)
    for stage in cur.stages:
        if stage.start_stage in replaced and (runs_dir / cur.run / stage.name / "DONE").is_file():
            print(f"note: {stage.name} was trained from {stage.start_stage}'s previous final/; remove "
                  f"{runs_dir / cur.run / stage.name} and rerun to train it from the new one", file=sys.stderr)
    return 0


def reselect_problems(cur: Curriculum, runs_dir: Path) -> list[str]:
    """Why ``--reselect`` would refuse a stage it would reselect (``--check --reselect``: nothing is evaluated)."""
    from rs_panda_grasp.training.checkpoints import reselect_problem

    problems = []
    for stage in cur.stages:
        stage_dir = runs_dir / cur.run / stage.name
        unchanged = stage.settings.select == "best" and (stage_dir / "stage.yaml").is_file() and not _selection_changed(stage, stage_dir)
        if not unchanged and (problem := reselect_problem(stage.settings.select, stage_dir)):
            problems.append(problem)
    return problems


def select_stages(cur: Curriculum, seed: int | None, names: list[str] | None) -> Curriculum:
    """The curriculum with every stage's seed replaced (run folder ``<run>/seed_<k>``) and/or only some stages."""
    stages = cur.stages
    if names:
        known = [s.name for s in stages]
        unknown = [n for n in names if n not in known]
        if unknown:
            raise ConfigError(f"{cur.path}: --stages: unknown stage(s) {', '.join(unknown)}; stages: {', '.join(known)}")
        stages = [s for s in stages if s.name in names]
    run = cur.run
    if seed is not None:
        if seed < 0:
            raise ConfigError(f"{cur.path}: --seed: expected a non-negative integer, got {seed}")
        for s in stages:
            s.config["seed"] = seed
        run = f"{cur.run}/seed_{seed}"
    return Curriculum(path=cur.path, run=run, stages=stages)


def _plain(text: str) -> str:
    """A docstring paragraph for --help: reST roles and double backquotes dropped."""
    return re.sub(r":\w+:`([^`]+)`", r"\1", text).replace("``", "")


def start_distribution_notes(cur: Curriculum) -> list[str]:
    """A note per stage that drops or changes a randomisation of the stage it starts from.

    Why: a stage's options come from ``defaults`` and the stage itself, never from its ``start_from``
    stage, so randomisation written in a base stage alone is silently absent from its fine-tunes.
    Often meant (Table 3 moves the cube), so a note, not an error.
    """
    by_name = {stage.name: stage for stage in cur.stages}
    notes = []
    for stage in cur.stages:
        start = by_name.get(stage.start_stage or "")
        if start is None:
            continue
        mine, theirs = stage.settings.env_options, start.settings.env_options
        differ = [f"{key} {mine.get(key)!r} (its start {theirs.get(key)!r})" for key in START_DISTRIBUTION_KEYS
                  if randomises(theirs.get(key)) and mine.get(key) != theirs.get(key)]
        if differ:
            notes.append(f"note: stage {stage.name!r} starts episodes otherwise than {start.name!r}, which it starts from: "
                         f"{'; '.join(differ)}. Options come from defaults and the stage itself, not from start_from")
    return notes


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m rs_panda_grasp.curriculum", description=_plain(__doc__.split("\n\n")[1]))
    parser.add_argument("--verbose", action="store_true", help="also show robosuite's start-up and controller-loading messages")
    parser.add_argument("config", nargs="?", help="curriculum YAML (see configs/)")
    parser.add_argument("--runs-dir", default="runs", type=output_folder, help="where runs/<run>/<stage>/ go (default: runs)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument("--check", action="store_true", help="validate the config (building each env once) and exit")
    parser.add_argument("--seed", type=int, default=None, help="train every stage with this seed instead; output goes to runs/<run>/seed_<k>/")
    parser.add_argument("--stages", nargs="+", default=None, metavar="NAME", help="run only these stages (a start_from stage must be done)")
    parser.add_argument("--reselect", action="store_true",
                        help="do not train: choose each finished stage's final/ again from its kept checkpoints by the "
                             "config's select: best and selection (only those keys and eval_episodes may differ from "
                             "the stage's stage.yaml; the previous records go to previous_selection/)")
    args = parser.parse_args(argv)
    if args.config is None:
        print(_usage(parser))
        return USAGE_EXIT
    try:
        cur = check_run_folder(load_config(args.config), args.seed, args.stages, args.runs_dir, args.reselect)
    except ConfigError as exc:
        print(exc, file=sys.stderr)
        return USAGE_EXIT
    for note in start_distribution_notes(cur):
        print(note)
    if args.check:
        if args.reselect and (problems := reselect_problems(cur, args.runs_dir)):
            print("\n".join(problems), file=sys.stderr)  # what --reselect itself would refuse
            return USAGE_EXIT
        print(f"{cur.path}: ok, {len(cur.stages)} stage{'s' if len(cur.stages) != 1 else ''} -> {args.runs_dir / cur.run}")
        return 0
    if args.reselect:
        return reselect(cur, args.runs_dir)
    from rs_panda_grasp.processes import quiet_forkserver
    from rs_panda_grasp.training.dagger_checkpoint import DaggerRoundError
    from rs_panda_grasp.training.divergence import TrainingDiverged

    if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
        # a script's background job (`cmd &`) starts with SIGINT ignored; training's own handler overrides that, so
        # override it from the start: `kill -INT` then stops pretraining and evaluation as it stops training
        signal.signal(signal.SIGINT, signal.default_int_handler)
    quiet_forkserver()  # now, not when the first worker pool starts mid-run: a Ctrl-C in its start-up would be lost
    try:
        run_curriculum(cur, args.runs_dir, progress=not args.no_progress)
    except KeyboardInterrupt:
        print("\ninterrupted; rerun the same command to resume from the latest checkpoint", file=sys.stderr)
        return 130
    except (TrainingDiverged, FolderBusy, DaggerRoundError) as exc:
        print(exc, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":  # the guard SubprocVecEnv's forkserver workers need
    sys.exit(main())
