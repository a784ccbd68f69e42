"""The paper's tables and figures, reproduced from a run directory, each beside the paper's number.

    python -m rs_panda_grasp.report RUN_DIR [--runs-root DIR] [--episodes 100] [--workers 2]

Writes ``RUN_DIR/REPORT.md`` and PNG figures in ``RUN_DIR/report/``. RUN_DIR is a curriculum
run (``runs/<run>/<stage>/...``). Stages are recognised by what they train, not by name: the
base stage starts from scratch with the baseline reward; the redundancy, smoothing and
obstacle stages are the first to weight ``joint_limits``, ``smoothness`` and train on
``PandaGraspObstacles``. Sibling runs under ``--runs-root`` (default: RUN_DIR's parent) whose
names contain ``offset10``, ``offset20``, ``moving``, ``one_shot`` and ``sac`` feed Table 3,
the one-shot comparison and the PPO/SAC overlays. Anything missing is listed as missing:
no number is ever filled in.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import pathlib
import sys
from dataclasses import dataclass, field
from typing import Any

import yaml

#: The paper's reported numbers (Tables 1-3, Section 5).
PAPER = {
    "table1": {"PandaGraspCube": "10/10", "PandaGraspSmallCube": "10/10", "PandaGraspCylinder": "10/10", "PandaGraspScrewdriver": "10/10"},
    "table2": {"robot joint noise 2%": "80%", "cube +-8 cm": "70% (20 trials)"},
    "table3": {"cube +10 cm": ("20%", "100%", "30 min"), "cube +20 cm": ("0%", "100%", "30 min"), "cube 100 mm/s": ("0%", "100%", "60 min")},
}

OBJECTS = ["PandaGraspCube", "PandaGraspSmallCube", "PandaGraspCylinder", "PandaGraspScrewdriver"]

#: The robust distribution R (issue 8): object xy uniform in +-8 cm around its nominal spot, 2% joint noise.
R_OPTIONS: dict[str, Any] = {"object_xy_range": [0.08, 0.08], "joint_noise": 0.02}
#: Table 1's "nominal spot": a small xy jitter so that a deterministic policy's episodes differ.
NOMINAL_JITTER: dict[str, Any] = {"object_xy_range": [0.01, 0.01], "joint_noise": 0.0}
#: Evaluation seeds start here: training draws its episodes from seeds 0-15 (one stream per env),
#: DAgger from 1,000,000+ and checkpoint selection from stage seed + 20,000.
REPORT_SEED = 424_242
#: Options that describe the training distribution, replaced by each cell's own distribution.
_DISTRIBUTION_KEYS = ("object_xy_range", "joint_noise", "object_offset", "objects")


@dataclass
class Stage:
    """One trained stage on disk."""

    name: str
    path: pathlib.Path
    config: dict[str, Any]
    order: int = 0

    @property
    def final(self) -> pathlib.Path | None:
        final = self.path / "final"
        return final if (final / "model.zip").exists() and (self.path / "DONE").exists() else None

    @property
    def weights(self) -> dict[str, float]:
        return dict((self.config.get("env_options") or {}).get("reward") or {})

    @property
    def env(self) -> str:
        return str(self.config.get("env", ""))

    @property
    def algo(self) -> str:
        return str(self.config.get("algo", "ppo")).lower()

    def curve(self) -> list[dict[str, float]]:
        path = self.path / "progress.csv"
        if not path.exists():
            return []
        with path.open() as f:
            rows = []
            for row in csv.DictReader(f):
                try:
                    rows.append({k: float(v) for k, v in row.items() if v not in (None, "")})
                except ValueError:
                    continue
            return rows


@dataclass
class Run:
    name: str
    path: pathlib.Path
    stages: list[Stage] = field(default_factory=list)


def load_run(path: pathlib.Path) -> Run:
    """Every stage directory (one holding ``stage.yaml``) of a run, in training order."""
    run = Run(path.name, path)
    for i, stage_yaml in enumerate(sorted(path.glob("*/stage.yaml"))):
        config = yaml.safe_load(stage_yaml.read_text()) or {}
        order = config.get("index", i)
        run.stages.append(Stage(stage_yaml.parent.name, stage_yaml.parent, config, int(order) if isinstance(order, int) else i))
    run.stages.sort(key=lambda s: s.order)
    return run


def classify(run: Run) -> dict[str, Stage]:
    """Roles of a curriculum's stages: base, redundancy, smoothing, obstacles."""
    roles: dict[str, Stage] = {}
    for stage in run.stages:
        w = stage.weights
        if "base" not in roles and not any(w.get(k, 0) for k in ("joint_limits", "smoothness", "collision")):
            roles["base"] = stage
        elif stage.env == "PandaGraspObstacles" and "obstacles" not in roles:
            roles["obstacles"] = stage
        elif w.get("smoothness", 0) and "smoothing" not in roles:
            roles["smoothing"] = stage
        elif w.get("joint_limits", 0) and "redundancy" not in roles:
            roles["redundancy"] = stage
    return roles


_EVALUATIONS: dict[str, dict] = {}


def _eval(stage: Stage | None, env: str, options: dict, episodes: int, workers: int | None, trace: bool = False):
    """One cell's evaluation (the same cell asked twice in a report is evaluated once)."""
    from rs_panda_grasp.evaluate import evaluate

    if stage is None or stage.final is None:
        return None
    key = json.dumps([str(stage.final.resolve()), env, options, episodes, trace], sort_keys=True, default=str)
    if key not in _EVALUATIONS:
        _EVALUATIONS[key] = evaluate(str(stage.final), env, options, episodes=episodes, seed=REPORT_SEED, workers=workers, trace=trace)
    return _EVALUATIONS[key]


def _frac(result: dict | None) -> str:
    if result is None:
        return "missing"
    return f"{result['successes']}/{result['episodes']}"


def _pct(result: dict | None) -> str:
    """Success with its 95% interval over *distinct* episodes (one distinct episode: no interval)."""
    if result is None:
        return "missing"
    distinct = result.get("distinct_episodes", result["episodes"])
    if distinct == 1:
        outcome = "succeeds" if result["successes"] else "fails"
        if result["episodes"] == 1:
            return f"{outcome} (1 episode)"
        return f"{outcome} (1 distinct start; {result['episodes']} identical episodes)"
    lo, hi = result["success_rate_ci95"]
    text = f"{100 * result['success_rate']:.0f}% ({result['successes']}/{result['episodes']}; 95% CI {100 * lo:.0f}-{100 * hi:.0f})"
    if distinct < result["episodes"]:
        text += f", only {distinct} distinct"
    return text


def _on(options: dict, distribution: dict) -> dict:
    """``options`` (horizon, reward...) with the training distribution replaced by ``distribution``."""
    out = {k: v for k, v in options.items() if k not in _DISTRIBUTION_KEYS}
    out.update(distribution)
    return out


def _sibling(root: pathlib.Path, key: str, exclude: pathlib.Path) -> Run | None:
    """The sibling run whose name contains ``key``, preferring ``<this run>_...`` names."""
    paths = [p for p in (root.iterdir() if root.exists() else []) if p.is_dir() and key in p.name]
    paths.sort(key=lambda p: (not p.name.startswith(exclude.name + "_"), p.name))
    for path in paths:
        if path.resolve() != exclude.resolve():
            run = load_run(path)
            if run.stages:
                return run
    return None


def _curve_columns(rows: list[dict[str, float]]) -> tuple[str | None, str | None, str | None, str | None]:
    """(timesteps, wall seconds, mean return, success rate) column names of a progress.csv."""
    if not rows:
        return None, None, None, None
    keys = list(rows[0])

    def pick(*needles: str) -> str | None:
        for needle in needles:
            for k in keys:
                if needle in k.lower():
                    return k
        return None

    return pick("timestep", "steps"), pick("wall", "time", "sec"), pick("return", "reward"), pick("success_rate", "success")


def _plot_curves(curves: dict[str, list[dict[str, float]]], path: pathlib.Path, x: str) -> bool:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    drawn = False
    for label, rows in curves.items():
        cs, cw, cr, cu = _curve_columns(rows)
        cx = cs if x == "steps" else cw
        if not rows or cx is None:
            continue
        xs = [r.get(cx, math.nan) + r.get("_offset_" + x, 0.0) for r in rows]
        style = dict(label=label, marker="o" if len(rows) < 30 else None, ms=3)
        if cr:
            axes[0].plot(xs, [r.get(cr, math.nan) for r in rows], **style)
        if cu:
            line = axes[1].plot(xs, [r.get(cu, math.nan) for r in rows], **style)[0]
            q0 = [r.get("q0_success_rate", math.nan) for r in rows]
            if any(not math.isnan(v) for v in q0) and any(r.get("q0_episodes", 0) != r.get("episodes", 0) for r in rows):
                # warm-started training: the success of episodes that began at q0 is the one evaluation sees
                axes[1].plot(xs, q0, ls="--", color=line.get_color(), label=f"{label}, from q0", ms=3)
        drawn = True
    for ax, title in zip(axes, ("mean episode return", "training success rate")):
        ax.set_xlabel("environment steps" if x == "steps" else "wall-clock seconds")
        ax.set_title(title)
        ax.grid(alpha=0.3)
        if drawn:
            ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return drawn


def chained_curves(run: Run) -> dict[str, list[dict[str, float]]]:
    """A curriculum's stage curves laid end to end (steps and wall-clock), as in the paper's Fig. 3."""
    out: dict[str, list[dict[str, float]]] = {}
    steps_offset = wall_offset = 0.0
    for stage in run.stages:
        rows = stage.curve()
        cs, cw, _, _ = _curve_columns(rows)
        for r in rows:
            r["_offset_steps"], r["_offset_wall"] = steps_offset, wall_offset
        out[f"{run.name}/{stage.name} ({stage.algo})"] = rows
        if rows and cs:
            steps_offset += max(r[cs] for r in rows)
        if rows and cw:
            wall_offset += max(r[cw] for r in rows)
    return out


def _plot_bars(values: dict[str, list[float]], path: pathlib.Path, ylabel: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, ax = plt.subplots(figsize=(7, 3.4))
    width = 0.8 / max(1, len(values))
    for i, (label, ys) in enumerate(values.items()):
        ax.bar(np.arange(1, 8) + (i - (len(values) - 1) / 2) * width, ys, width, label=label)
    ax.set_xlabel("joint")
    ax.set_ylabel(ylabel)
    ax.set_xticks(range(1, 8))
    ax.legend()
    ax.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def _plot_traces(traces: dict[str, Any], key: str, path: pathlib.Path, ylabel: str, dt: float) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(traces), figsize=(5 * len(traces), 3.4), sharey=True, squeeze=False)
    for ax, (label, trace) in zip(axes[0], traces.items()):
        data = trace[key]
        for j in range(data.shape[1]):
            ax.plot([dt * (t + 1) for t in range(data.shape[0])], data[:, j], label=f"joint {j + 1}", lw=1)
        ax.set_title(label)
        ax.set_xlabel("time (s)")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel(ylabel)
    axes[0][-1].legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def build_report(run_dir: str | pathlib.Path, runs_root: str | pathlib.Path | None = None, episodes: int = 10, workers: int | None = None) -> pathlib.Path:
    """Evaluate what the run holds and write REPORT.md with its figures; returns the report path."""
    run_dir = pathlib.Path(run_dir)
    if not run_dir.is_dir():
        raise FileNotFoundError(f"run directory {run_dir} does not exist")
    run = load_run(run_dir)
    if not run.stages:
        raise ValueError(f"{run_dir}: no stage directories (with stage.yaml) found")
    _EVALUATIONS.clear()  # checkpoints may have changed since an earlier report in this process
    root = pathlib.Path(runs_root) if runs_root else run_dir.parent
    fig_dir = run_dir / "report"
    fig_dir.mkdir(exist_ok=True)
    roles = classify(run)
    base = roles.get("base")
    missing: list[str] = []
    lines = [f"# Report: run `{run.name}`", ""]
    lines += ["Stages found: " + ", ".join(f"`{s.name}` ({s.algo}, {s.env}{'' if s.final else ', unfinished'})" for s in run.stages), ""]
    lines += ["Roles: " + ", ".join(f"{k} = `{v.name}`" for k, v in roles.items()), ""]
    seeds = f"seeds {REPORT_SEED}-{REPORT_SEED + episodes - 1}"
    lines += [f"Every cell: {episodes} deterministic episodes from q0, {seeds} (no training or selection seed), success = any step "
              "grasped with the object lifted `lift_height` (0.1 m) above rest. Intervals are 95% Wilson intervals over distinct episodes. "
              "**R** = object xy uniform in +-8 cm x +-8 cm around its nominal spot and 2% joint noise.", ""]
    # Every evaluation keeps the base stage's horizon and reward weights (so returns compare).
    base_opts = dict((base.config.get("env_options") or {}) if base else {})
    base_opts.pop("scripted_start", None)  # training-only warm starts: evaluate from the task's start
    base_opts.pop("objects", None)

    # Table 1: objects
    lines += [f"## Table 1: objects (base policy; {episodes} episodes a cell, {seeds})", "",
              "Nominal: each object at its nominal spot with a uniform +-1 cm xy jitter (so that episodes differ), no joint noise. R: as above.", "",
              "| object | nominal spot +-1 cm | R | paper (nominal) |", "|---|---|---|---|"]
    if base is None or base.final is None:
        missing.append("base policy (finished base stage)")
    for obj in OBJECTS:
        nominal = _eval(base, obj, _on(base_opts, NOMINAL_JITTER), episodes, workers)
        robust = _eval(base, obj, _on(base_opts, R_OPTIONS), episodes, workers)
        lines.append(f"| {obj} | {_pct(nominal)} | {_pct(robust)} | {PAPER['table1'][obj]} |")
    lines.append("")

    # Table 2: variations
    lines += [f"## Table 2: varied starts, nominal cube (base policy; {episodes} episodes a cell, {seeds})", "",
              "| variation | ours | paper |", "|---|---|---|"]
    noise = _eval(base, "PandaGraspCube", _on(base_opts, {"joint_noise": 0.02}), episodes, workers)
    sideways = _eval(base, "PandaGraspCube", _on(base_opts, {"object_xy_range": [0.0, 0.08]}), episodes, workers)
    robust_cube = _eval(base, "PandaGraspCube", _on(base_opts, R_OPTIONS), episodes, workers)
    lines.append(f"| robot joint noise 2% (cube at its nominal spot) | {_pct(noise)} | {PAPER['table2']['robot joint noise 2%']} |")
    lines.append(f"| cube uniform in +-8 cm sideways (no joint noise) | {_pct(sideways)} | {PAPER['table2']['cube +-8 cm']} |")
    lines.append(f"| R: +-8 cm x +-8 cm and 2% joint noise | {_pct(robust_cube)} | - |")
    lines.append("")

    # Further training seeds of the base stage (runs/<run>/seed_<k>/base)
    others = sorted(p for p in run_dir.glob("seed_*/base") if (p / "stage.yaml").is_file())
    if others:
        lines += [f"## Base stage, every training seed ({episodes} episodes a cell, {seeds})", "",
                  "| training seed | " + " | ".join(f"{o} on R" for o in OBJECTS) + " | cube, 2% noise |", "|---" * (len(OBJECTS) + 2) + "|"]
        for stage in [base] + [Stage(p.parent.name + "/base", p, yaml.safe_load((p / "stage.yaml").read_text()) or {}) for p in others]:
            if stage is None:
                continue
            cells = [_pct(_eval(stage, obj, _on(base_opts, R_OPTIONS), episodes, workers)) for obj in OBJECTS]
            cells.append(_pct(_eval(stage, "PandaGraspCube", _on(base_opts, {"joint_noise": 0.02}), episodes, workers)))
            lines.append(f"| {stage.config.get('seed', '?')} (`{stage.name}`) | " + " | ".join(cells) + " |")
        lines.append("")

    # A Ray sweep's aggregate over seeds (rs_panda_grasp.sweep), when the run has one
    aggregate = run_dir / "aggregate.md"
    if aggregate.is_file():
        body = aggregate.read_text().splitlines()
        lines += ["## Across training seeds (`python -m rs_panda_grasp.sweep`)", ""] + body[1:] + [""]

    # Table 3: adaptation
    lines += ["## Table 3: adaptation by fine-tuning", "", "| variable | base policy | adapted policy | retraining | paper base / adapted / time |", "|---|---|---|---|---|"]
    for key, label in (("offset10", "cube +10 cm"), ("offset20", "cube +20 cm"), ("moving", "cube 100 mm/s")):
        sibling = _sibling(root, key, run_dir)
        adapted = sibling.stages[-1] if sibling else None
        if adapted is None:
            missing.append(f"adaptation run *{key}* under {root}")
            lines.append(f"| {label} | missing | missing | missing | {' / '.join(PAPER['table3'][label])} |")
            continue
        env = adapted.env
        opts = {**base_opts, **(adapted.config.get("env_options") or {})}
        opts.pop("scripted_start", None)
        before = _eval(base, env, opts, episodes, workers)
        after = _eval(adapted, env, opts, episodes, workers)
        rows = adapted.curve()
        _, cw, _, _ = _curve_columns(rows)
        minutes = f"{rows[-1][cw] / 60:.0f} min" if rows and cw else "missing"
        lines.append(f"| {label} | {_pct(before)} | {_pct(after)} | {minutes} | {' / '.join(PAPER['table3'][label])} |")
    lines.append("")

    # Fig. 7: joint limits
    lines += ["## Fig. 7: steps with a joint inside the 15% limit band", ""]
    red = roles.get("redundancy")
    smooth = roles.get("smoothing")
    tune_env = base.env if base else "PandaGraspCube"
    tune_opts = _on(base_opts, R_OPTIONS)
    r_base = _eval(base, tune_env, tune_opts, episodes, workers)
    r_red = _eval(red, tune_env, tune_opts, episodes, workers)
    r_smooth = _eval(smooth, tune_env, tune_opts, episodes, workers)
    lines += [f"Fine-tuning stages on R ({tune_env}, {episodes} episodes a cell, {seeds}); targets: success >= 95%, "
              "band <= 2% of steps (redundancy), mean |qddot| and torque smoothness <= 50% of the base's (smoothing).", "",
              "| policy | success | steps with a joint in the band | mean abs qddot (rad/s^2) | torque smoothness (N m/step) |", "|---|---|---|---|---|"]
    for label, result in (("base", r_base), ("redundancy-tuned", r_red), ("smoothing-tuned", r_smooth)):
        if result:
            lines.append(f"| {label} | {_pct(result)} | {result['joint_limit_step_percent']:.1f}% | {result['mean_abs_qacc']:.3f} | {result['torque_smoothness']:.4f} |")
    lines.append("")
    if r_base and r_red:
        _plot_bars(
            {"base": r_base["joint_limit_step_percent_per_joint"], "redundancy-tuned": r_red["joint_limit_step_percent_per_joint"]},
            fig_dir / "fig7_joint_limits.png",
            "% of steps in the 15% band",
        )
        lines += ["![joint limits](report/fig7_joint_limits.png)", "",
                  f"Any joint in the band: base {r_base['joint_limit_step_percent']:.1f}% of steps, redundancy-tuned {r_red['joint_limit_step_percent']:.1f}% (paper: 0% after tuning).", ""]
    else:
        missing.append("Fig. 7 (base and redundancy stages)")
        lines += ["missing: needs finished base and redundancy stages", ""]

    # Figs. 8-9: smoothing
    lines += ["## Figs. 8-9: joint velocities and torques over an episode", ""]
    t_base = _eval(base, "PandaGraspCube", _on(base_opts, {}), 1, 1, trace=True)
    t_smooth = _eval(smooth, "PandaGraspCube", _on(base_opts, {}), 1, 1, trace=True)
    if t_base and t_smooth:
        traces = {"base": t_base["trace"], "smoothing-tuned": t_smooth["trace"]}
        _plot_traces(traces, "torque", fig_dir / "fig8_torques.png", "commanded torque (N m)", 1 / 250)
        _plot_traces(traces, "joint_velocity", fig_dir / "fig9_joint_velocities.png", "joint velocity (rad/s)", 1 / 250)
        lines += ["![torques](report/fig8_torques.png)", "", "![velocities](report/fig9_joint_velocities.png)", "",
                  f"One episode, nominal cube (seed {REPORT_SEED}): torque smoothness (mean |tau_t - tau_t-1|) base {t_base['torque_smoothness']:.4f}, "
                  f"smoothing-tuned {t_smooth['torque_smoothness']:.4f} N m; mean |qddot| {t_base['mean_abs_qacc']:.3f} vs {t_smooth['mean_abs_qacc']:.3f} rad/s^2.", ""]
    else:
        missing.append("Figs. 8-9 (base and smoothing stages)")
        lines += ["missing: needs finished base and smoothing stages", ""]

    # Obstacles
    lines += ["## Obstacle avoidance (Section 5.2.3)", ""]
    obst = roles.get("obstacles")
    o_opts = _on(base_opts, {"joint_noise": 0.02})
    o_base = _eval(base, "PandaGraspObstacles", o_opts, episodes, workers)
    o_tuned = _eval(obst, "PandaGraspObstacles", o_opts, episodes, workers)
    if o_base and o_tuned:
        lines += [f"Obstacle scene with 2% joint noise, {episodes} episodes, {seeds}; target: >= 95% success and no episode with a collision.", "",
                  "| policy | success | episodes with collision |", "|---|---|---|",
                  f"| base | {_pct(o_base)} | {o_base['episodes_with_collision']}/{o_base['episodes']} |",
                  f"| obstacle-tuned | {_pct(o_tuned)} | {o_tuned['episodes_with_collision']}/{o_tuned['episodes']} |", "",
                  "Paper: the base policy lifts but collides; the tuned one lifts without collisions.", ""]
    else:
        missing.append("obstacle comparison (base and obstacles stages)")
        lines += ["missing: needs finished base and obstacles stages", ""]

    # Learning curves
    lines += ["## Learning curves (Figs. 5-6, 10-15)", ""]
    curves = chained_curves(run)
    sac = _sibling(root, "sac", run_dir)
    if sac:
        curves.update(chained_curves(sac))
    else:
        missing.append(f"SAC run (*sac*) under {root} for the PPO/SAC overlay")
    if _plot_curves(curves, fig_dir / "curves_steps.png", "steps"):
        _plot_curves(curves, fig_dir / "curves_wall.png", "wall")
        lines += ["![against steps](report/curves_steps.png)", "", "![against wall-clock](report/curves_wall.png)", ""]
    else:
        missing.append("learning curves (progress.csv)")
        lines += ["missing: no progress.csv found", ""]

    # One-shot
    lines += ["## One-shot training with all penalties (Section 5.3)", ""]
    one = _sibling(root, "one_shot", run_dir)
    if one and one.stages:
        r_one = _eval(one.stages[-1], "PandaGraspObstacles", o_opts, episodes, workers)
        r_cur = o_tuned
        if _plot_curves({f"{one.name} (one-shot)": one.stages[-1].curve(), **chained_curves(run)}, fig_dir / "one_shot.png", "steps"):
            lines += ["![one-shot vs curriculum](report/one_shot.png)", ""]
        lines += [f"One-shot final policy on the obstacle scene: {_pct(r_one)}; curriculum's final: {_pct(r_cur)}. Paper: one-shot fails to lift after 11.5M steps.", ""]
    else:
        missing.append(f"one-shot run (*one_shot*) under {root}")
        lines += ["missing", ""]

    lines += ["## Missing", ""] + ([f"- {m}" for m in missing] or ["- nothing"]) + [""]
    report = run_dir / "REPORT.md"
    tmp = report.with_suffix(".md.tmp")
    tmp.write_text("\n".join(lines))
    tmp.replace(report)
    (fig_dir / "missing.json").write_text(json.dumps(missing, indent=2))
    return report


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m rs_panda_grasp.report", description="Write RUN_DIR/REPORT.md.")
    parser.add_argument("--verbose", action="store_true", help="also show robosuite's start-up and controller-loading messages")
    parser.add_argument("run_dir")
    parser.add_argument("--runs-root", help="where sibling runs live (default: RUN_DIR's parent)")
    parser.add_argument("--episodes", type=int, default=100, help="evaluation episodes per table cell (paper: 10)")
    parser.add_argument("--workers", type=int)
    args = parser.parse_args(argv)
    try:
        path = build_report(args.run_dir, args.runs_root, args.episodes, args.workers)
    except (FileNotFoundError, ValueError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
