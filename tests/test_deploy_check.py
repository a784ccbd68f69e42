"""The real-robot check: command statistics on known signals, the limiter, and the 1 kHz run."""

from __future__ import annotations

import json

import numpy as np
import pytest

from rs_panda_grasp.deploy_check import (
    FRANKA_MAX_JOINT_ACCELERATION,
    FRANKA_MAX_JOINT_JERK,
    FRANKA_MAX_JOINT_VELOCITY,
    CommandMonitor,
    RateLimiter,
    main,
)


def test_monitor_reports_a_known_step():
    monitor = CommandMonitor(dt=1e-3)
    step = np.zeros(7)
    step[2] = 0.01  # joint 3 steps to 0.01 rad/s at the 4th tick
    for k in range(10):
        monitor(step if k >= 3 else np.zeros(7))
    r = monitor.report()
    assert r["max_velocity"][2] == pytest.approx(0.01)
    assert r["max_acceleration"][2] == pytest.approx(10.0)  # 0.01 rad/s in 1 ms
    assert r["max_jerk"][2] == pytest.approx(1e4)  # 0 -> 10 rad/s^2 in 1 ms (and back)
    assert r["max_velocity"][0] == 0.0
    assert r["ticks"] == 10 and r["violating_ticks"] == 2  # joint 3's jerk limit 5,000 at the step and after
    assert r["acceleration_ok"] and not r["jerk_ok"]


def test_monitor_reports_a_known_ramp():
    monitor = CommandMonitor(dt=1e-3)
    for k in range(1, 101):
        monitor(np.full(7, 0.002 * k))  # 2 rad/s^2 on every joint, from rest
    r = monitor.report()
    np.testing.assert_allclose(r["max_velocity"], 0.2)
    np.testing.assert_allclose(r["max_acceleration"], 2.0)
    np.testing.assert_allclose(r["max_jerk"], 2000.0)  # only the start of the ramp
    assert r["violating_ticks"] == 0 and r["velocity_ok"] and r["acceleration_ok"] and r["jerk_ok"]


def test_rate_limiter_keeps_every_limit_and_reaches_the_target():
    limiter, monitor = RateLimiter(dt=1e-3), CommandMonitor(dt=1e-3)
    target = np.array([1.0, -1.0, 3.0, 0.5, -0.2, 2.0, -3.0])
    for _ in range(2000):
        out = monitor(limiter(target))
    r = monitor.report()
    assert r["violating_ticks"] == 0
    assert np.all(np.array(r["max_acceleration"]) <= FRANKA_MAX_JOINT_ACCELERATION + 1e-9)
    assert np.all(np.array(r["max_jerk"]) <= FRANKA_MAX_JOINT_JERK + 1e-6)
    np.testing.assert_allclose(out, np.clip(target, -FRANKA_MAX_JOINT_VELOCITY, FRANKA_MAX_JOINT_VELOCITY), atol=1e-6)


def test_deploy_check_runs_at_1khz_and_flags_violations(tmp_path, capsys):
    out = tmp_path / "check.json"
    rc = main(["scripted", "--episodes", "1", "--env-option", "horizon=120", "--json", str(out)])
    result = json.loads(out.read_text())
    assert result["env_options"]["physics_timestep"] == 1e-3
    assert result["commands"]["ticks"] == 120 * 4  # 250 Hz policy, 1 kHz references
    assert result["within_limits"] is False and rc == 1  # the scripted grasp's references jump
    assert "VIOLATES" in capsys.readouterr().out
    rc = main(["scripted", "--episodes", "1", "--env-option", "horizon=120", "--rate-limit", "--json", str(out)])
    limited = json.loads(out.read_text())
    assert limited["within_limits"] and limited["commands"]["violating_ticks"] == 0
    assert limited["stop"]["commands"]["violating_ticks"] == 0 and limited["position_limits"]["within_limits"]
    assert rc == (0 if limited["passes"] else 1)


def test_deploy_check_bad_input(capsys):
    assert main(["no/such/policy.onnx"]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert main(["scripted", "--episodes", "0"]) == 2


def test_check_defaults_to_the_held_out_seed():
    """``check`` writes the seed out (a light import); it must stay the one every other tool starts from."""
    import inspect

    from rs_panda_grasp.deploy_check import check
    from rs_panda_grasp.policies import HELD_OUT_SEED

    assert inspect.signature(check).parameters["seed"].default == HELD_OUT_SEED


def test_torque_monitor_reports_a_known_step():
    from rs_panda_grasp.deploy_check import FRANKA_MAX_TORQUE_RATE, TorqueMonitor

    monitor = TorqueMonitor(dt=1e-3)
    tau = np.zeros(7)
    tau[0] = 0.5  # 0.5 N m in 1 ms from rest: 500 N m/s, within the 1000 N m/s limit
    monitor(tau)
    monitor(tau * 3)  # +1 N m in 1 ms: 1000 N m/s, on the limit
    r = monitor.report()
    assert r["max_torque"][0] == pytest.approx(1.5) and r["max_torque_rate"][0] == pytest.approx(1000.0)
    assert r["within_limits"] and r["violating_ticks"] == 0 and r["torque_rate_limit"] == FRANKA_MAX_TORQUE_RATE
    monitor(tau * 6)  # +1.5 N m in 1 ms
    assert not monitor.report()["within_limits"] and monitor.report()["violating_ticks"] == 1


def test_franka_torque_is_the_law_without_gravity_and_friction():
    """At rest with a zero reference it is zero (the robot adds gravity itself); in motion it is
    M kv (qdot_ref - qdot) plus the bias forces less gravity, and the model's gravity is left as it was."""
    import mujoco

    from rs_panda_grasp.deploy_check import franka_torque
    from rs_panda_grasp.gym_env import make_task

    env = make_task("PandaGraspCube", {"joint_noise": 0.02})
    try:
        env.reset()
        model, data, law = env.sim.model._model, env.sim.data._data, env._law
        scratch = np.zeros(model.nv)
        gravity = model.opt.gravity.copy()
        np.testing.assert_allclose(franka_torque(model, data, law, np.zeros(7), scratch), 0.0, atol=1e-9)
        for _ in range(20):
            env.step(np.array([0.8, -0.6, 0.5, 0.7, -0.9, 0.6, 0.9, 0.0]))
        ref = np.full(7, 0.3)
        tau = franka_torque(model, data, law, ref, scratch)
        np.testing.assert_array_equal(model.opt.gravity, gravity)
        at_rest = mujoco.MjData(model)  # gravity alone: the same pose, no velocity
        at_rest.qpos[:] = data.qpos
        mujoco.mj_forward(model, at_rest)
        vec = np.zeros(model.nv)
        vec[law.dof] = law.kv * (ref - data.qvel[law.dof])
        inertial = np.zeros(model.nv)
        mujoco.mj_mulM(model, data, inertial, vec)
        expected = inertial[law.dof] + data.qfrc_bias[law.dof] - at_rest.qfrc_bias[law.dof]
        np.testing.assert_allclose(tau, expected, atol=1e-9)
        assert np.abs(data.qfrc_bias[law.dof] - at_rest.qfrc_bias[law.dof]).max() > 1e-4  # it did move: Coriolis is there
    finally:
        env.close()


def test_check_reports_the_torque_interface_and_refuses_rate_options():
    from rs_panda_grasp.deploy_check import check

    result = check("scripted", "PandaGraspCube", {"horizon": 60}, episodes=1)
    t = result["torque_interface"]
    assert t["ticks"] == result["commands"]["ticks"] == 60 * 4 and len(t["max_torque"]) == 7
    assert max(t["max_torque"]) > 0 and result["policy_rate_hz"] == 250
    for option in ("control_freq", "physics_timestep"):
        with pytest.raises(ValueError, match=f"'{option}' is fixed by the check"):
            check("scripted", "PandaGraspCube", {option: 100}, episodes=1)


def test_check_runs_a_real_cells_departures_as_evaluate_does():
    """A 20 ms delay is what evaluate's --perturb gives: the scripted grasp, which lifts on time, then misses."""
    from rs_panda_grasp.deploy_check import check
    from rs_panda_grasp.evaluate import evaluate

    on_time = check("scripted", "PandaGraspCube", {}, episodes=1)
    late = check("scripted", "PandaGraspCube", {}, episodes=1, perturbations={"action_delay": 5})
    assert late["perturbations"] == {"action_delay": 5} and on_time["perturbations"] == {}
    assert on_time["successes"] == 1 and late["successes"] == 0
    assert evaluate("scripted", "PandaGraspCube", {}, episodes=1, workers=1, perturbations={"action_delay": 5})["successes"] == 0
    with pytest.raises(ValueError, match="unknown perturbation"):
        check("scripted", "PandaGraspCube", {}, episodes=1, perturbations={"action_dela": 5})


def test_position_monitor_reports_the_closest_approach_and_ticks_past_a_limit():
    from rs_panda_grasp.deploy_check import PositionMonitor
    from rs_panda_grasp.franka import FRANKA_JOINT_LOWER, FRANKA_JOINT_UPPER

    monitor = PositionMonitor()
    middle = (FRANKA_JOINT_LOWER + FRANKA_JOINT_UPPER) / 2
    monitor(middle)
    near = middle.copy()
    near[3] = FRANKA_JOINT_UPPER[3] - 0.01  # joint 4 1 cm-rad short of its upper limit
    monitor(near)
    r = monitor.report()
    assert r["within_limits"] and r["violating_ticks"] == 0 and r["min_margin"][3] == pytest.approx(0.01)
    past = middle.copy()
    past[5] = FRANKA_JOINT_LOWER[5] - 0.002  # joint 6 past its lower limit
    monitor(past)
    r = monitor.report()
    assert not r["within_limits"] and r["violating_ticks"] == 1 and r["ticks"] == 3
    assert r["min_margin"][5] == pytest.approx(-0.002) and r["min_margin"][3] == pytest.approx(0.01)
    assert r["min_position"][5] == pytest.approx(FRANKA_JOINT_LOWER[5] - 0.002)


def test_franka_position_limits_are_the_models():
    from rs_panda_grasp.franka import FRANKA_JOINT_LOWER, FRANKA_JOINT_UPPER
    from rs_panda_grasp.gym_env import make_task

    env = make_task("PandaGraspCube", {})
    try:
        np.testing.assert_allclose(env._joint_low, FRANKA_JOINT_LOWER, atol=1e-6)
        np.testing.assert_allclose(env._joint_high, FRANKA_JOINT_UPPER, atol=1e-6)
    finally:
        env.close()


def test_stop_phase_brakes_from_the_episodes_last_command():
    """The stop continues the episode's stream: through the limiter it brakes within every velocity-interface
    limit (a stop monitor that forgot the last command would see a jump to it); raw, the zero command is one
    policy interval's ramp (4 ms), over the acceleration limit. The arm is mid-reach at step 120, so it moves."""
    from rs_panda_grasp.deploy_check import check

    limited = check("scripted", "PandaGraspCube", {"horizon": 120}, episodes=1, rate_limit=True)
    stop = limited["stop"]
    assert stop["episodes_at_rest"] == 1 and stop["commands"]["violating_ticks"] == 0
    assert stop["commands"]["ticks"] == 500 and limited["position_limits"]["ticks"] == 120 * 4 + 500
    assert max(stop["commands"]["max_velocity"]) > 0.5  # it had speed to lose ...
    assert stop["max_command_at_rest_ms"] > 20  # ... which the acceleration limits take time to brake
    assert max(stop["max_joint_travel"]) > 0.01
    raw = check("scripted", "PandaGraspCube", {"horizon": 120}, episodes=1)
    assert raw["stop"]["max_command_at_rest_ms"] == 4.0 and raw["stop"]["commands"]["violating_ticks"] > 0
    assert not raw["stop"]["within_limits"] and not raw["passes"]
    held = check("scripted", "PandaGraspCube", {}, episodes=1, rate_limit=True)["stop"]
    assert held["held_before"] == 1 and held["held_after"] == 1  # the scripted grasp ends holding the cube, and keeps it
    none = check("scripted", "PandaGraspCube", {"horizon": 30}, episodes=1, stop_seconds=0)
    assert none["stop"] is None and none["position_limits"]["ticks"] == 30 * 4


def test_deploy_check_refuses_a_bad_stop(capsys):
    assert main(["scripted", "--episodes", "1", "--stop-seconds", "-1"]) == 2
    assert "stop_seconds must be a finite number >= 0" in capsys.readouterr().err
    assert main(["scripted", "--episodes", "1", "--stop-seconds", "nan"]) == 2
