"""How an evaluation's result reads on the terminal: one line a metric, the interval over distinct
episodes, the failure kinds, a mixed scene's successes per object and per drawn friction or mass."""

from __future__ import annotations


def format_percent(rate: float) -> str:
    """A rate as a percentage with one decimal where it has one (199/200 is 99.5%, not a rounded 100%)."""
    text = f"{100 * rate:.1f}"
    return text[:-2] if text.endswith(".0") else text


def _success_line(result: dict) -> str:
    lo, hi = result["success_rate_ci95"]
    n, k = result["distinct_episodes"], result["distinct_successes"]
    if result["episodes"] == 1:
        return f"  success            1 episode: {'succeeds' if k else 'fails'}"
    if n == 1:
        outcome = "succeeds" if k else "fails"
        return (f"  success            1 distinct start ({result['episodes']} identical episodes): {outcome}; "
                "no interval from one trial (randomise the env: object_xy_range, joint_noise)")
    line = f"  success            {result['successes']}/{result['episodes']} = {format_percent(result['success_rate'])}% "
    if n < result["episodes"]:
        line += f"(only {n} distinct episodes, {k} successful; 95% CI over them {100 * lo:.0f}-{100 * hi:.0f}%)"
    else:
        line += f"(95% CI {100 * lo:.0f}-{100 * hi:.0f}%)"
    return line


def _failure_lines(result: dict) -> list[str]:
    counts = result.get("failures") or {}
    if not any(counts.values()):
        return []
    return ["  failures           " + ", ".join(f"{kind.replace('_', ' ')} {n}" for kind, n in counts.items() if n)]


def _object_lines(result: dict) -> list[str]:
    rows = result.get("per_object") or {}
    width = max([11, *map(len, rows)])  # the label column: "object cube" lines up with the other labels
    return [f"  object {name:<{width}} {row['successes']}/{row['episodes']} = {format_percent(row['successes'] / row['episodes'])}%"
            + "".join(f", {kind.replace('_', ' ')} {k}" for kind, k in row["failures"].items() if k)
            for name, row in rows.items()]


def _factor_lines(result: dict) -> list[str]:
    """Successes per bin of each per-episode dynamics factor the evaluation drew (friction, mass)."""
    lines = []
    for table, label in (("per_friction", "grasp friction"), ("per_mass", "object mass   ")):
        lines += [f"  {label} x{name:<7} {row['successes']}/{row['episodes']} = "
                  f"{format_percent(row['successes'] / row['episodes'])}%" for name, row in (result.get(table) or {}).items()]
    return lines


def _band_line(result: dict) -> str:
    line = f"  joint-limit band   {result['joint_limit_step_percent']:.1f}% of steps"
    if "joint_limit_reentry_step_percent" not in result:  # a result written before the split
        return line
    reentry = result["joint_limit_reentry_step_percent"]
    start = result["joint_limit_step_percent"] - reentry
    return (line + f": {start:.1f}% while a joint that started in it has not left yet, {reentry:.1f}% with a joint "
            f"back in it ({result['episodes_reentering_band']} of {result['episodes']} episodes)")


def format_result(result: dict) -> str:
    """The result of :func:`rs_panda_grasp.evaluate.evaluate` as the command prints it."""
    lift = result["time_to_first_lift_mean_s"]
    return "\n".join(
        [
            f"{result['checkpoint']} on {result['env']} "
            + " ".join(f"{k}={v}" for k, v in result["env_options"].items() if k != "reward")
            + "".join(f"\n  perturbed          {k}={v}" for k, v in result.get("perturbations", {}).items())
            + (f"\n  weights            {result['weights']}" if "weights" in result else "")
            + (f"\n  object orientation {result['policy_object_orientation']}" if "policy_object_orientation" in result else ""),
            _success_line(result),
            f"  mean return        {result['mean_return']:.1f} +- {result['std_return']:.1f}",
            f"  steps with success {result['mean_success_steps']:.1f} per episode",
            _band_line(result),
            f"  mean |qddot|       {result['mean_abs_qacc']:.3f} rad/s^2",
            f"  torque smoothness  {result['torque_smoothness']:.4f} N m per step",
            f"  collisions         {result['collision_steps']} steps, {result['episodes_with_collision']} episodes",
            f"  first lift         {'-' if lift is None else f'{lift:.2f} s'}",
            *_failure_lines(result),
            *_object_lines(result),
            *_factor_lines(result),
            f"  ({result['wall_seconds']:.1f} s on {result['workers']} worker(s))",
        ]
    )
