"""A Jacobian-based scripted grasp proves the task solvable and success detected."""

from rs_panda_grasp.scripted import ScriptedGrasp, run_scripted_episode


def test_scripted_grasp_lifts_the_cube_and_succeeds(cube_env):
    result = run_scripted_episode(cube_env, ScriptedGrasp())
    assert result["success"], result
    assert result["max_object_height"] > 0.1
    assert result["success_steps"] > 50
    info = result["final_info"]
    assert info["left_finger_contact"] and info["right_finger_contact"] and info["phase"] == "lift"
    assert info["terms"]["lift_success"] == 1.0 and info["terms"]["lift_contact"] == 1.0


def test_scripted_grasp_without_lift_is_not_successful(cube_env):
    result = run_scripted_episode(cube_env, ScriptedGrasp(do_lift=False))
    assert result["final_stage"] == "hold"
    assert result["final_info"]["grasped"], "it does grasp the cube"
    assert not result["success"] and result["success_steps"] == 0
    assert result["max_object_height"] < 0.02
