"""Run a curriculum: ``python -m rs_panda_grasp.curriculum CONFIG.yaml [--runs-dir runs]``.

The stages of the config run in order, each in ``<runs-dir>/<run>/<stage>/`` (layout in
:mod:`rs_panda_grasp.train`), a stage with ``start_from`` warm-starting from that stage's
``final/`` or from a checkpoint path. Everything is validated before the first step: a bad config
prints one line ``file: key: problem`` and exits with status 2, writing nothing.

Rerunning the same command continues where the last run stopped: stages with ``DONE`` are
skipped, the unfinished stage resumes from its latest checkpoint. A stage folder whose
``stage.yaml`` differs from the config's stage is refused (exit 2) rather than mixed: pick another
``run`` name or remove that folder.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import yaml

from rs_panda_grasp.config import CONFIGS_DIR, STAGE_DEFAULTS, ConfigError, Curriculum, TrainingDiverged, deep_merge, load_config, shipped_configs, stage_yaml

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


def check_existing_output(cur: Curriculum, runs_dir: Path) -> None:
    """Refuse to continue a run whose finished or started stages were made by a different config."""
    for stage in cur.stages:
        existing = runs_dir / cur.run / stage.name / "stage.yaml"
        if not existing.is_file():
            continue
        # a key added to the schema since that run, at its default, is no difference
        before = deep_merge(STAGE_DEFAULTS, yaml.safe_load(existing.read_text()))
        now = yaml.safe_load(stage_yaml(stage))
        if before != now:
            keys = sorted(k for k in set(before) | set(now) if before.get(k) != now.get(k))
            raise ConfigError(
                f"{cur.path}: stages[{stage.index}]: differs from {existing} in {', '.join(keys)}; "
                "use another run name (run:) or remove that folder"
            )


def run_curriculum(cur: Curriculum, runs_dir: Path, progress: bool = True) -> dict[str, dict]:
    """Run (or finish) every stage in order; returns each stage's evaluation."""
    from rs_panda_grasp.train import run_stage  # heavy imports (torch, SB3) only once validated

    run_dir = runs_dir / cur.run
    results: dict[str, dict] = {}
    for stage in cur.stages:
        stage_dir = run_dir / stage.name
        cfg = stage.config
        head = f"[{stage.index + 1}/{len(cur.stages)}] {stage.name}: {cfg['algo'].upper()} on {cfg['env']}, {cfg['timesteps']:,} steps"
        if (stage_dir / "DONE").is_file():
            print(f"{head}: done, skipping", flush=True)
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
    return results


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


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m rs_panda_grasp.curriculum", description=__doc__.split("\n\n")[1])
    parser.add_argument("--verbose", action="store_true", help="also show robosuite's start-up and controller-loading messages")
    parser.add_argument("config", nargs="?", help="curriculum YAML (see configs/)")
    parser.add_argument("--runs-dir", default="runs", type=Path, help="where runs/<run>/<stage>/ go (default: runs)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument("--check", action="store_true", help="validate the config (building each env once) and exit")
    parser.add_argument("--seed", type=int, default=None, help="train every stage with this seed instead; output goes to runs/<run>/seed_<k>/")
    parser.add_argument("--stages", nargs="+", default=None, metavar="NAME", help="run only these stages (a start_from stage must be done)")
    args = parser.parse_args(argv)
    if args.config is None:
        print(_usage(parser))
        return USAGE_EXIT
    try:
        cur = select_stages(load_config(args.config), args.seed, args.stages)
        check_existing_output(cur, args.runs_dir)
    except ConfigError as exc:
        print(exc, file=sys.stderr)
        return USAGE_EXIT
    if args.check:
        print(f"{cur.path}: ok, {len(cur.stages)} stages -> {args.runs_dir / cur.run}")
        return 0
    try:
        run_curriculum(cur, args.runs_dir, progress=not args.no_progress)
    except KeyboardInterrupt:
        print("\ninterrupted; rerun the same command to resume from the latest checkpoint", file=sys.stderr)
        return 130
    except TrainingDiverged as exc:
        print(exc, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":  # the guard SubprocVecEnv's forkserver workers need
    sys.exit(main())
