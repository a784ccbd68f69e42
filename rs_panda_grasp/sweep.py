"""Multi-seed curricula on Ray: each seed's whole curriculum is one Ray task; then an aggregate per stage.

    python -m rs_panda_grasp.sweep CONFIG.yaml --seeds 0 1 2 [--runs-dir runs] [--address ADDRESS]
        [--cpus-per-trial 1] [--stages NAME ...] [--no-aggregate]

Seed k's curriculum goes to ``runs/<run>/seed_<k>/<stage>/``, the same layout and files as the
curriculum runner writes (it *is* the curriculum runner, called inside a Ray task with every
stage's seed set to k). The config is validated, and every seed's existing output checked against
it, before Ray starts: a bad config is one line and exit status 2, nothing written. Without
``--address`` a local Ray is started with the machine's cores and shut down at the end; with it
the tasks go to that cluster (whose workers must see this checkout and ``--runs-dir`` at the same
paths, e.g. a shared file system); a ``host:port`` or ``ray://host:port`` that does not take a TCP
connection within a few seconds is refused before Ray starts (Ray itself would retry for minutes). Rerunning after an interruption skips finished seeds, and
within a seed finished stages, and resumes unfinished stages from their latest checkpoints.

At the end ``runs/<run>/aggregate.json`` and ``aggregate.md`` hold, per stage, the deterministic
evaluation success of every seed found under ``runs/<run>/seed_*`` (its ``eval.json``), their mean
with a 95% t-interval across seeds, and ``aggregate_<stage>.png`` the training success curve, mean
and band (min-max) over seeds. Those evaluations are the stages' own (``eval_episodes`` episodes from
seed k + 10,000, so neighbouring seeds share most starts): for a held-out comparison evaluate every
seed's stage on the same episodes (``evaluate ... --seed 424242 --json``). Seeds go to ``seed_<k>/``,
seed 0 included; the curriculum runner without ``--seed`` writes the run's top level instead.

Ctrl-C cancels every running seed gently (a ``KeyboardInterrupt`` inside its task, which Ray's
workers, in their own process groups, would otherwise never see): each saves a checkpoint as the
curriculum runner's Ctrl-C does, and the rerun resumes it. Exit status 130.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import socket
import sys
import time
from pathlib import Path
from typing import Any

from rs_panda_grasp.config import ConfigError, load_config
from rs_panda_grasp.curriculum import check_run_folder, select_stages
from rs_panda_grasp.files import output_folder

USAGE_EXIT = 2
#: Two-sided 95% Student-t quantiles by degrees of freedom (df > 30: the normal 1.96).
T95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262, 10: 2.228,
       12: 2.179, 15: 2.131, 20: 2.086, 25: 2.060, 30: 2.042}


def t_quantile(df: int) -> float:
    """The 95% two-sided t quantile for ``df`` degrees of freedom (the next smaller tabulated df)."""
    if df > 30:
        return 1.96
    return T95[max(k for k in T95 if k <= df)]


def mean_interval(values: list[float]) -> tuple[float, float, float]:
    """Mean and 95% t-interval (clipped to [0, 1]) of per-seed success rates."""
    n = len(values)
    mean = sum(values) / n
    if n < 2:
        return mean, float("nan"), float("nan")
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))
    half = t_quantile(n - 1) * sd / math.sqrt(n)
    return mean, max(0.0, mean - half), min(1.0, mean + half)


#: The exit status of a sweep stopped by Ctrl-C (as the curriculum runner's: 128 + SIGINT).
INTERRUPTED_EXIT = 130
#: How long a stopped sweep waits for its running seeds to save their checkpoints (s).
STOP_WAIT_SECONDS = 300
#: How long an explicit ``--address`` may take to accept a TCP connection: Ray itself retries a dead one for minutes.
PROBE_SECONDS = 5.0
#: Ray Client's port when a ``ray://`` address names none.
RAY_CLIENT_PORT = 10001
MAX_PORT = 65535


def address_problem(address: str, timeout: float = PROBE_SECONDS) -> str | None:
    """Why nothing answers at a Ray ``--address`` (``host:port`` or ``ray://host[:port]``), or None.

    A TCP connect within ``timeout`` seconds, so a mistyped or dead address is one line, not minutes of
    Ray's GCS retries. ``auto``, ``local`` and other schemes are left to Ray: there is no fixed port to try.
    """
    rest = address.strip()
    if rest.startswith("ray://"):
        rest, default_port = rest[len("ray://"):].split("/")[0], RAY_CLIENT_PORT
    elif "://" in rest or rest in ("auto", "local", ""):
        return None
    else:
        default_port = None
    host, colon, port_text = rest.rpartition(":")  # an IPv6 host comes in brackets: [::1]:6379
    if not colon:
        host, port_text = rest, ""
    host = host.strip("[]")
    if not host or (not port_text and default_port is None):
        return f"--address {address!r}: expected host:port, ray://host:port, auto or local"
    try:
        port = int(port_text) if port_text else default_port
    except ValueError:
        return f"--address {address!r}: the port {port_text!r} is not a number"
    if not 0 < port <= MAX_PORT:
        return f"--address {address!r}: the port {port} is not in 1-{MAX_PORT}"
    try:
        with socket.create_connection((host, port), timeout=timeout):
            return None
    except OSError as error:
        reason = "timed out" if isinstance(error, TimeoutError) else (error.strerror or type(error).__name__)
        return f"--address {address}: nothing answers at {host}:{port} ({reason}); start the cluster (ray start --head) or leave --address out"


def failure_line(exc: BaseException) -> str:
    """One line for a seed's failure: the task's own exception if it raised one, else what Ray says."""
    cause = getattr(exc, "cause", None)
    for error in (cause, exc):
        if error is not None:
            text = str(error).strip()
            return f"{type(error).__name__}: {text.splitlines()[0]}" if text else type(error).__name__
    return type(exc).__name__


def stop_gracefully(ray: Any, pending: dict) -> None:
    """Ctrl-C: Ray's workers are in their own process groups and never see it. Cancel each running seed the
    gentle way (a KeyboardInterrupt inside it, so its stage checkpoints as the curriculum runner's Ctrl-C
    does), wait for them, and say how to go on. A second Ctrl-C stops at once, losing what was unsaved."""
    print(f"\ninterrupted: asking seed(s) {', '.join(str(s) for s in pending.values())} to save a checkpoint "
          "(Ctrl-C again to stop at once)", file=sys.stderr, flush=True)
    for ref in pending:
        ray.cancel(ref, force=False)
    try:
        ray.wait(list(pending), num_returns=len(pending), timeout=STOP_WAIT_SECONDS)
    except KeyboardInterrupt:
        for ref in pending:
            ray.cancel(ref, force=True)
    print("interrupted; rerun the same command to resume each seed from its latest checkpoint", file=sys.stderr, flush=True)


def seeds_on_disk(run_dir: Path, stages: list[str]) -> set[int]:
    """The seeds whose ``seed_<k>/`` folder holds an evaluated stage of ``stages``."""
    found = set()
    for folder in run_dir.glob("seed_*"):
        if folder.name[5:].isdigit() and any((folder / name / "eval.json").is_file() for name in stages):
            found.add(int(folder.name[5:]))
    return found


def seed_done(run_dir: Path, seed: int, stages: list[str]) -> bool:
    return all((run_dir / f"seed_{seed}" / name / "DONE").is_file() for name in stages)


def _run_seed(config: str, seed: int, runs_dir: str, stages: list[str] | None) -> dict[str, Any]:
    """One Ray task: the whole curriculum for one seed (resuming whatever it finds)."""
    import torch

    torch.set_num_threads(1)
    from rs_panda_grasp.curriculum import run_curriculum

    cur = select_stages(load_config(config), seed, stages)
    t0 = time.perf_counter()
    results = run_curriculum(cur, Path(runs_dir), progress=False)
    return {"seed": seed, "seconds": time.perf_counter() - t0, "stages": {k: v["success_rate"] for k, v in results.items()}}


def _curve(stage_dir: Path) -> list[tuple[int, float]]:
    path = stage_dir / "progress.csv"
    if not path.is_file():
        return []
    with open(path, newline="") as fh:
        return [(int(r["timesteps"]), float(r["success_rate"])) for r in csv.DictReader(fh) if r.get("success_rate") not in (None, "", "nan")]


def aggregate(run_dir: Path, seeds: list[int], stages: list[str]) -> dict[str, Any]:
    """Per stage: every seed's evaluation success, mean and 95% t-interval; curves mean and band."""
    out: dict[str, Any] = {"run": run_dir.name, "seeds": seeds, "stages": {}}
    lines = [f"# Seeds {', '.join(map(str, seeds))} of `{run_dir.name}`", "",
             "Deterministic evaluation success of each seed's selected policy (its `eval.json`), mean and 95% t-interval across seeds.", "",
             "| stage | " + " | ".join(f"seed {s}" for s in seeds) + " | mean (95% CI) |", "|---" * (len(seeds) + 2) + "|"]
    for name in stages:
        per_seed: dict[int, float] = {}
        episodes: dict[int, int] = {}
        for seed in seeds:
            eval_path = run_dir / f"seed_{seed}" / name / "eval.json"
            if eval_path.is_file():
                result = json.loads(eval_path.read_text())
                per_seed[seed] = float(result["success_rate"])
                episodes[seed] = int(result["episodes"])
        entry: dict[str, Any] = {"success_rate": {str(k): v for k, v in per_seed.items()}, "episodes": {str(k): v for k, v in episodes.items()}}
        if per_seed:
            mean, lo, hi = mean_interval(list(per_seed.values()))
            entry.update(mean=mean, ci95=[lo, hi])
            ci = "" if math.isnan(lo) else f" ({100 * lo:.0f}-{100 * hi:.0f})"
            cells = [f"{100 * per_seed[s]:.0f}% of {episodes[s]}" if s in per_seed else "missing" for s in seeds]
            lines.append(f"| {name} | " + " | ".join(cells) + f" | {100 * mean:.0f}%{ci} |")
        else:
            lines.append(f"| {name} | " + " | ".join("missing" for _ in seeds) + " | missing |")
        curves = {s: _curve(run_dir / f"seed_{s}" / name) for s in seeds}
        curves = {s: c for s, c in curves.items() if c}
        if curves and _plot_band(curves, run_dir / f"aggregate_{name}.png", name):
            entry["curve"] = f"aggregate_{name}.png"
        out["stages"][name] = entry
    lines += [""] + [f"![{n}](aggregate_{n}.png)" for n in stages if "curve" in out["stages"][n]] + [""]
    (run_dir / "aggregate.json").write_text(json.dumps(out, indent=2) + "\n")
    (run_dir / "aggregate.md").write_text("\n".join(lines))
    return out


def _plot_band(curves: dict[int, list[tuple[int, float]]], path: Path, title: str) -> bool:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    end = min(c[-1][0] for c in curves.values())
    start = max(c[0][0] for c in curves.values())
    if end <= start:
        return False
    grid = np.linspace(start, end, 100)
    ys = np.array([np.interp(grid, [t for t, _ in c], [y for _, y in c]) for c in curves.values()])
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.fill_between(grid, ys.min(axis=0), ys.max(axis=0), alpha=0.3, label=f"min-max over {len(curves)} seeds")
    ax.plot(grid, ys.mean(axis=0), label="mean")
    ax.set_xlabel("timesteps")
    ax.set_ylabel("training success rate")
    ax.set_title(title)
    ax.set_ylim(-0.02, 1.02)
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return True


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m rs_panda_grasp.sweep", description="Run a curriculum for several seeds on Ray.")
    parser.add_argument("config", help="curriculum YAML")
    parser.add_argument("--seeds", type=int, nargs="+", required=True, help="training seeds, one Ray task each")
    parser.add_argument("--runs-dir", default="runs", type=output_folder, help="where runs/<run>/seed_<k>/ go (default: runs)")
    parser.add_argument("--address", default=None, help="an existing Ray cluster: host:port, ray://host:port or auto "
                        f"(default: start a local Ray); a host:port is tried first and refused if nothing answers in {PROBE_SECONDS:g} s")
    parser.add_argument("--cpus-per-trial", type=float, default=1.0, help="CPUs Ray reserves per seed (default 1)")
    parser.add_argument("--stages", nargs="+", default=None, metavar="NAME", help="only these stages")
    parser.add_argument("--no-aggregate", action="store_true", help="skip the aggregate tables and curves")
    parser.add_argument("--verbose", action="store_true", help="also show robosuite's start-up and controller-loading messages")
    args = parser.parse_args(argv)
    if len(set(args.seeds)) != len(args.seeds) or any(s < 0 for s in args.seeds):
        print(f"{args.config}: --seeds: expected distinct non-negative integers, got {args.seeds}", file=sys.stderr)
        return USAGE_EXIT
    if args.cpus_per_trial <= 0:
        print(f"--cpus-per-trial must be positive, got {args.cpus_per_trial}", file=sys.stderr)
        return USAGE_EXIT
    problem = address_problem(args.address) if args.address is not None else None
    if problem:
        print(problem, file=sys.stderr)
        return USAGE_EXIT
    try:  # everything is checked before Ray starts
        here = args.address is None  # a cluster's workers check their own torch device when they load the config
        base = load_config(args.config, check_device=here)
        names = [s.name for s in select_stages(base, None, args.stages).stages]
        for seed in args.seeds:
            check_run_folder(load_config(args.config, check_envs=False, check_device=here), seed, args.stages, args.runs_dir)
    except ConfigError as exc:
        print(exc, file=sys.stderr)
        return USAGE_EXIT
    run_dir = args.runs_dir / base.run
    todo = [s for s in args.seeds if not seed_done(run_dir, s, names)]
    for seed in sorted(set(args.seeds) - set(todo)):
        print(f"seed {seed}: every stage done, skipping", flush=True)
    if todo:
        import ray

        started = not ray.is_initialized()
        if started:
            os.environ.setdefault("RAY_ACCEPT_LOCAL_CLUSTER_WITHOUT_ADDRESS", "1")
            ray.init(address=args.address, include_dashboard=False, logging_level="WARNING", log_to_driver=True)
        try:
            if args.address is None and ray.cluster_resources().get("CPU", 0.0) < args.cpus_per_trial:
                print(f"--cpus-per-trial {args.cpus_per_trial:g}: this machine's Ray has {ray.cluster_resources().get('CPU', 0.0):g} CPUs; "
                      "no seed could ever start", file=sys.stderr)
                return USAGE_EXIT
            task = ray.remote(num_cpus=args.cpus_per_trial)(_run_seed)
            pending = {task.remote(str(Path(args.config).resolve()), seed, str(args.runs_dir.resolve()), args.stages): seed for seed in todo}
            print(f"{len(pending)} seed(s) submitted to Ray: {', '.join(map(str, todo))}", flush=True)
            failed = []
            try:
                while pending:
                    ready, _ = ray.wait(list(pending), num_returns=1)
                    seed = pending.pop(ready[0])
                    try:
                        result = ray.get(ready[0])
                        summary = ", ".join(f"{k} {100 * v:.0f}%" for k, v in result["stages"].items()) or "nothing left to train"
                        print(f"seed {seed}: done in {result['seconds']:.0f} s ({summary})", flush=True)
                    except ray.exceptions.RayError as exc:  # the task's own error, a crashed worker, lost memory...
                        failed.append(seed)
                        print(f"seed {seed}: failed: {failure_line(exc)}", file=sys.stderr, flush=True)
            except KeyboardInterrupt:
                stop_gracefully(ray, pending)
                return INTERRUPTED_EXIT
        finally:
            if started:
                ray.shutdown()
        if failed:
            return 1
    if not args.no_aggregate:
        seeds = sorted(set(args.seeds) | seeds_on_disk(run_dir, names))  # a later sweep of a few seeds keeps the others
        aggregate(run_dir, seeds, names)
        print(f"wrote {run_dir / 'aggregate.md'} and {run_dir / 'aggregate.json'} (seeds {', '.join(map(str, seeds))})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
