"""The paper's tables and figures, reproduced from a run directory, each beside the paper's number.

    python -m rs_panda_grasp.report RUN_DIR [--runs-root DIR] [--episodes 100] [--workers 2]

Writes ``RUN_DIR/REPORT.md`` and PNG figures in ``RUN_DIR/report/``. RUN_DIR is a curriculum
run (``runs/<run>/<stage>/...``). Stages are recognised by what they train, not by name: the
base stage starts from scratch with the baseline reward; the redundancy, smoothing and
obstacle stages are the first to weight ``joint_limits``, ``smoothness`` and train on
``PandaGraspObstacles``. Sibling runs under ``--runs-root`` (default: RUN_DIR's parent) whose
names contain ``offset10``, ``offset20``, ``moving``, ``one_shot`` and ``sac`` feed Table 3,
the one-shot comparison (every ``one_shot`` run, ``report_one_shot``) and the learning-curve overlay;
the PPO/SAC section pairs any two runs that trained PPO and SAC from scratch on one task
(``report_algorithms``). Anything missing is listed as missing:
no number is ever filled in.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import sys
from dataclasses import dataclass, field
from typing import Any

import yaml

from rs_panda_grasp.files import atomic_write_text
from rs_panda_grasp.gym_env import split_options
from rs_panda_grasp.report_figures import (
    chained_curves,
    curve_columns,
    plot_bars,
    plot_curves,
    plot_traces,
)
from rs_panda_grasp.report_algorithms import pair_ppo_sac, ppo_against_sac
from rs_panda_grasp.report_one_shot import Scene, one_shot_section
from rs_panda_grasp.report_cells import REPORT_SEED, forget_evaluations
from rs_panda_grasp.report_cells import evaluate_cell as _eval
from rs_panda_grasp.report_cells import on_distribution as _on
from rs_panda_grasp.report_cells import percent as _pct
from rs_panda_grasp.report_runs import Run, Stage, classify, load_run, sibling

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
@dataclass
class _Context:
    """What every section of the report reads (and the lines and missing items it appends to)."""

    run: Run
    run_dir: pathlib.Path
    root: pathlib.Path
    fig_dir: pathlib.Path
    roles: dict[str, Stage]
    base: Stage | None
    base_opts: dict[str, Any]
    episodes: int
    workers: int | None
    seeds: str
    lines: list[str]
    missing: list[str]
    obstacle_options: dict[str, Any] = field(default_factory=dict)
    obstacle_tuned: dict | None = None
    obstacle_any_options: dict[str, Any] = field(default_factory=dict)
    obstacle_any_tuned: dict | None = None


def _table1(c: _Context) -> None:
    """Table 1: objects."""
    base, base_opts, episodes, workers, seeds, lines = c.base, c.base_opts, c.episodes, c.workers, c.seeds, c.lines
    missing = c.missing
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


def _table2(c: _Context) -> None:
    """Table 2: variations."""
    base, base_opts, episodes, workers, seeds, lines = c.base, c.base_opts, c.episodes, c.workers, c.seeds, c.lines
    lines += [f"## Table 2: varied starts, nominal cube (base policy; {episodes} episodes a cell, {seeds})", "",
              "| variation | ours | paper |", "|---|---|---|"]
    noise = _eval(base, "PandaGraspCube", _on(base_opts, {"joint_noise": 0.02}), episodes, workers)
    sideways = _eval(base, "PandaGraspCube", _on(base_opts, {"object_xy_range": [0.0, 0.08]}), episodes, workers)
    robust_cube = _eval(base, "PandaGraspCube", _on(base_opts, R_OPTIONS), episodes, workers)
    lines.append(f"| robot joint noise 2% (cube at its nominal spot) | {_pct(noise)} | {PAPER['table2']['robot joint noise 2%']} |")
    lines.append(f"| cube uniform in +-8 cm sideways (no joint noise) | {_pct(sideways)} | {PAPER['table2']['cube +-8 cm']} |")
    lines.append(f"| R: +-8 cm x +-8 cm and 2% joint noise | {_pct(robust_cube)} | - |")
    lines.append("")


def _seeds(c: _Context) -> None:
    """Further training seeds of the base stage (runs/<run>/seed_<k>/base)."""
    run_dir, base, base_opts, episodes, workers, seeds = c.run_dir, c.base, c.base_opts, c.episodes, c.workers, c.seeds
    lines = c.lines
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


def _sweep(c: _Context) -> None:
    """A Ray sweep's aggregate over seeds (rs_panda_grasp.sweep), when the run has one."""
    run_dir, lines = c.run_dir, c.lines
    aggregate = run_dir / "aggregate.md"
    if aggregate.is_file():
        body = aggregate.read_text().splitlines()
        lines += ["## Across training seeds (`python -m rs_panda_grasp.sweep`)", ""] + body[1:] + [""]


def _table3(c: _Context) -> None:
    """Table 3: adaptation."""
    run_dir, root, base, base_opts, episodes = c.run_dir, c.root, c.base, c.base_opts, c.episodes
    workers, lines, missing = c.workers, c.lines, c.missing
    lines += ["## Table 3: adaptation by fine-tuning", "", "| variable | base policy | adapted policy | retraining | paper base / adapted / time |", "|---|---|---|---|---|"]
    for key, label in (("offset10", "cube +10 cm"), ("offset20", "cube +20 cm"), ("moving", "cube 100 mm/s")):
        found = sibling(root, key, run_dir)
        adapted = found.stages[-1] if found else None
        if adapted is None:
            missing.append(f"adaptation run *{key}* under {root}")
            lines.append(f"| {label} | missing | missing | missing | {' / '.join(PAPER['table3'][label])} |")
            continue
        env = adapted.env
        opts = {**base_opts, **split_options(adapted.config.get("env_options") or {})[0]}
        before = _eval(base, env, opts, episodes, workers)
        after = _eval(adapted, env, opts, episodes, workers)
        rows = adapted.curve()
        _, cw, _, _ = curve_columns(rows)
        minutes = f"{rows[-1][cw] / 60:.0f} min" if rows and cw else "missing"
        lines.append(f"| {label} | {_pct(before)} | {_pct(after)} | {minutes} | {' / '.join(PAPER['table3'][label])} |")
    lines.append("")


def _fig7(c: _Context) -> None:
    """Fig. 7: joint limits."""
    fig_dir, roles, base, base_opts, episodes, workers = c.fig_dir, c.roles, c.base, c.base_opts, c.episodes, c.workers
    seeds, lines, missing = c.seeds, c.lines, c.missing
    lines += ["## Fig. 7: steps with a joint inside the 15% limit band", ""]
    red = roles.get("redundancy")
    smooth = roles.get("smoothing")
    tune_env = base.env if base else "PandaGraspCube"
    tune_opts = _on(base_opts, R_OPTIONS)
    r_base = _eval(base, tune_env, tune_opts, episodes, workers)
    r_red = _eval(red, tune_env, tune_opts, episodes, workers)
    r_smooth = _eval(smooth, tune_env, tune_opts, episodes, workers)
    r_obst = _eval(roles.get("obstacles"), tune_env, tune_opts, episodes, workers)
    lines += [f"Fine-tuning stages on R ({tune_env}, no obstacles; {episodes} episodes a cell, {seeds}); targets: success >= 95% for every stage, "
              "band <= 2% of steps (redundancy), mean |qddot| and torque smoothness <= 50% of the base's (smoothing).", "",
              "| policy | success | steps with a joint in the band | of them with a joint back in its band (episodes) | mean abs qddot (rad/s^2) | torque smoothness (N m/step) |",
              "|---|---|---|---|---|---|"]
    for label, result in (("base", r_base), ("redundancy-tuned", r_red), ("smoothing-tuned", r_smooth), ("obstacle-tuned", r_obst)):
        if result:
            lines.append(f"| {label} | {_pct(result)} | {result['joint_limit_step_percent']:.1f}% | {result['joint_limit_reentry_step_percent']:.1f}% "
                         f"({result['episodes_reentering_band']}) | {result['mean_abs_qacc']:.3f} | {result['torque_smoothness']:.4f} |")
    if r_base:
        from rs_panda_grasp.evaluate import evaluate

        floor = evaluate("limit_exit", tune_env, tune_opts, episodes=episodes, seed=REPORT_SEED, workers=workers)
        lines += ["", f"Floor of the band metric on these starts: `limit_exit` (every joint in the band driven out at full "
                      f"speed from step 0, nothing else) spends {floor['joint_limit_step_percent']:.1f}% of steps in it: 2% "
                      "joint noise puts the elbow inside its band in about half the starts, and under the paper's velocity "
                      "gains it takes ~15 steps at a saturated command to leave. The steps with a joint *back* in its band, after "
                      "having been out of it, are the ones a policy causes (`evaluate.BandSteps`); the floor has none."]
    lines.append("")
    if r_base and r_red:
        plot_bars(
            {"base": r_base["joint_limit_step_percent_per_joint"], "redundancy-tuned": r_red["joint_limit_step_percent_per_joint"]},
            fig_dir / "fig7_joint_limits.png",
            "% of steps in the 15% band",
        )
        lines += ["![joint limits](report/fig7_joint_limits.png)", "",
                  f"Any joint in the band: base {r_base['joint_limit_step_percent']:.1f}% of steps, redundancy-tuned {r_red['joint_limit_step_percent']:.1f}% (paper: 0% after tuning).", ""]
    else:
        missing.append("Fig. 7 (base and redundancy stages)")
        lines += ["missing: needs finished base and redundancy stages", ""]


def _figs8_9(c: _Context) -> None:
    """Figs. 8-9: smoothing."""
    fig_dir, base, base_opts, lines, missing = c.fig_dir, c.base, c.base_opts, c.lines, c.missing
    smooth = c.roles.get("smoothing")
    lines += ["## Figs. 8-9: joint velocities and torques over an episode", ""]
    t_base = _eval(base, "PandaGraspCube", _on(base_opts, {}), 1, 1, trace=True)
    t_smooth = _eval(smooth, "PandaGraspCube", _on(base_opts, {}), 1, 1, trace=True)
    if t_base and t_smooth:
        traces = {"base": t_base["trace"], "smoothing-tuned": t_smooth["trace"]}
        plot_traces(traces, "torque", fig_dir / "fig8_torques.png", "commanded torque (N m)", 1 / 250)
        plot_traces(traces, "joint_velocity", fig_dir / "fig9_joint_velocities.png", "joint velocity (rad/s)", 1 / 250)
        lines += ["![torques](report/fig8_torques.png)", "", "![velocities](report/fig9_joint_velocities.png)", "",
                  f"One episode, nominal cube (seed {REPORT_SEED}): torque smoothness (mean |tau_t - tau_t-1|) base {t_base['torque_smoothness']:.4f}, "
                  f"smoothing-tuned {t_smooth['torque_smoothness']:.4f} N m; mean |qddot| {t_base['mean_abs_qacc']:.3f} vs {t_smooth['mean_abs_qacc']:.3f} rad/s^2.", ""]
    else:
        missing.append("Figs. 8-9 (base and smoothing stages)")
        lines += ["missing: needs finished base and smoothing stages", ""]


def _collision_table(base: dict, tuned: dict) -> list[str]:
    """Success and collision episodes of the base and the obstacle-tuned policy on one scene."""
    rows = ["| policy | success | episodes with collision |", "|---|---|---|"]
    for label, result in (("base", base), ("obstacle-tuned", tuned)):
        rows.append(f"| {label} | {_pct(result)} | {result['episodes_with_collision']}/{result['episodes']} |")
    return rows


def _obstacles(c: _Context) -> None:
    """Obstacles."""
    roles, base, base_opts, episodes, workers, seeds = c.roles, c.base, c.base_opts, c.episodes, c.workers, c.seeds
    lines, missing = c.lines, c.missing
    lines += ["## Obstacle avoidance (Section 5.2.3)", ""]
    obst = roles.get("obstacles")
    o_opts = _on(base_opts, {"joint_noise": 0.02})
    o_base = _eval(base, "PandaGraspObstacles", o_opts, episodes, workers)
    o_tuned = _eval(obst, "PandaGraspObstacles", o_opts, episodes, workers)
    if o_base and o_tuned:
        lines += [f"Obstacle scene with 2% joint noise, {episodes} episodes, {seeds}; target: >= 95% success and no episode with a collision.", "",
                  *_collision_table(o_base, o_tuned), "",
                  "Paper: the base policy lifts but collides; the tuned one lifts without collisions.", ""]
        a_opts = _on(base_opts, {**R_OPTIONS, "obstacle_probability": 1.0})
        a_base = _eval(base, "PandaGraspAnyObjectObstacles", a_opts, episodes, workers)
        a_tuned = _eval(obst, "PandaGraspAnyObjectObstacles", a_opts, episodes, workers)
        if a_base and a_tuned:
            lines += [f"Beyond the paper: any of the four objects on R with the two cylinders around it (PandaGraspAnyObjectObstacles), "
                      f"{episodes} episodes, {seeds}.", "",
                      *_collision_table(a_base, a_tuned), ""]
        c.obstacle_any_options, c.obstacle_any_tuned = a_opts, a_tuned
    else:
        missing.append("obstacle comparison (base and obstacles stages)")
        lines += ["missing: needs finished base and obstacles stages", ""]
    c.obstacle_options, c.obstacle_tuned = o_opts, o_tuned


def _curves(c: _Context) -> None:
    """Learning curves."""
    run, run_dir, root, fig_dir, lines, missing = c.run, c.run_dir, c.root, c.fig_dir, c.lines, c.missing
    lines += ["## Learning curves (Figs. 5-6, 10-15)", ""]
    curves = chained_curves(run)
    other = _other_algorithm(c)
    if other:
        curves.update(chained_curves(other))
    else:
        mine = run.stages[0].algo.upper() if run.stages else "PPO"
        missing.append(f"a {'SAC' if mine == 'PPO' else 'PPO'} run from scratch on this run's task under {root} for the PPO/SAC overlay")
    if plot_curves(curves, fig_dir / "curves_steps.png", "steps"):
        plot_curves(curves, fig_dir / "curves_wall.png", "wall")
        lines += ["![against steps](report/curves_steps.png)", "", "![against wall-clock](report/curves_wall.png)", ""]
    else:
        missing.append("learning curves (progress.csv)")
        lines += ["missing: no progress.csv found", ""]


def _other_algorithm(c: _Context) -> Run | None:
    """The run whose curves the overlay adds: the other algorithm of the PPO/SAC pair (by task, whatever the names),
    else a sibling named *sac* for a PPO run, as before pairs were by task."""
    own = c.run_dir.resolve()
    mine = c.run.stages[0].algo if c.run.stages else "ppo"
    paired = [s for s in pair_ppo_sac(c.root, c.run_dir)[:2] if s is not None and s.algo != mine and s.path.parent.resolve() != own]
    if paired:
        return load_run(paired[0].path.parent)
    return sibling(c.root, "sac", c.run_dir) if mine == "ppo" else None


def _ppo_sac(c: _Context) -> None:
    """Figs. 5-6: PPO against SAC on the same task."""
    ppo_against_sac(c.root, c.run_dir, c.fig_dir, c.episodes, c.workers, c.lines, c.missing)


def _one_shot(c: _Context) -> None:
    """Section 5.3: every one-shot sibling on the paper's obstacle scene and on any object on R with the cylinders."""
    scenes = [Scene("Obstacle scene with 2% joint noise", "PandaGraspObstacles", c.obstacle_options, c.obstacle_tuned)]
    if c.obstacle_any_options:
        scenes.append(Scene("Any of the four objects on R with the two cylinders around it", "PandaGraspAnyObjectObstacles",
                            c.obstacle_any_options, c.obstacle_any_tuned))
    one_shot_section(c.root, c.run, c.roles.get("obstacles"), scenes, c.fig_dir, c.episodes, c.workers, c.seeds, c.lines, c.missing)


def _penalty_weights(c: _Context) -> None:
    """Penalty weights: each term's learning curve per weight (configs/recommended_weights.yaml)."""
    from rs_panda_grasp.penalty_curves import write_figure

    c.lines += ["## Penalty weights", ""]
    rows = write_figure(c.root, c.fig_dir / "penalty_weights.png")
    if rows:
        c.lines += ["Each penalty alone from the base at weights around the recommended one; the term per step is unweighted "
                    "(joints in the band; tanh(mean abs(qddot)); share of steps in collision), training episodes (sampled actions).", "",
                    "![penalty weights](report/penalty_weights.png)", "", *rows, ""]
    else:
        c.missing.append(f"penalty-weight runs (recommended_weights) under {c.root}")
        c.lines += ["missing", ""]


_SECTIONS = (_table1, _table2, _seeds, _sweep, _table3, _fig7, _figs8_9, _obstacles, _curves, _ppo_sac, _one_shot, _penalty_weights)


def build_report(run_dir: str | pathlib.Path, runs_root: str | pathlib.Path | None = None, episodes: int = 10, workers: int | None = None,
                 out: str | pathlib.Path | None = None) -> pathlib.Path:
    """Evaluate what the run holds and write REPORT.md with its figures (in ``out``, default the run folder); returns its path."""
    from rs_panda_grasp.files import output_problem
    from rs_panda_grasp.policies import check_episode_counts

    check_episode_counts(episodes, workers)
    run_dir = pathlib.Path(run_dir)
    if not run_dir.is_dir():
        raise FileNotFoundError(f"run directory {run_dir} {'is a file, not a folder' if run_dir.exists() else 'does not exist'}")
    if (run_dir / "stage.yaml").is_file():
        raise ValueError(f"{run_dir} is a stage folder; give its run folder, {run_dir.parent}")
    out_dir = pathlib.Path(out) if out is not None else run_dir
    if problem := output_problem(out_dir, folder=True):
        raise ValueError(f"--out: {problem}")
    if runs_root is not None and not pathlib.Path(runs_root).is_dir():
        raise FileNotFoundError(f"--runs-root {runs_root} is not a folder (the sibling runs' parent)")
    run = load_run(run_dir)
    if not run.stages:
        raise ValueError(f"{run_dir}: no stage directories (with stage.yaml) found")
    forget_evaluations()
    root = pathlib.Path(runs_root) if runs_root else run_dir.parent
    fig_dir = out_dir / "report"
    fig_dir.mkdir(parents=True, exist_ok=True)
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
    base_opts, _ = split_options((base.config.get("env_options") or {}) if base else {})  # no training warm start
    base_opts.pop("objects", None)
    c = _Context(run, run_dir, root, fig_dir, roles, base, base_opts, episodes, workers, seeds, lines, missing)
    for section in _SECTIONS:
        section(c)
    lines += ["## Missing", ""] + ([f"- {m}" for m in missing] or ["- nothing"]) + [""]
    report = out_dir / "REPORT.md"
    atomic_write_text(report, "\n".join(lines))
    (fig_dir / "missing.json").write_text(json.dumps(missing, indent=2))
    return report


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m rs_panda_grasp.report", description="Write RUN_DIR/REPORT.md (or OUT/REPORT.md).")
    parser.add_argument("--verbose", action="store_true", help="also show robosuite's start-up and controller-loading messages")
    parser.add_argument("run_dir", help="a curriculum run folder (runs/<run>, holding its stage folders)")
    parser.add_argument("--runs-root", help="where sibling runs live (default: RUN_DIR's parent)")
    parser.add_argument("--episodes", type=int, default=100, help="evaluation episodes per table cell (default 100; paper: 10)")
    parser.add_argument("--workers", type=int, help="processes (default: min(2, cores))")
    parser.add_argument("--out", help="write REPORT.md and report/ here instead of RUN_DIR (a quick --episodes 2 look then "
                                      "leaves the run's report as it was)")
    args = parser.parse_args(argv)
    try:
        path = build_report(args.run_dir, args.runs_root, args.episodes, args.workers, args.out)
    except (FileNotFoundError, ValueError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
