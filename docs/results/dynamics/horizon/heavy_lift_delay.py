"""The smoothing teacher on two episodes of R (seeds 424392, 424421, the 6 cm cube) at the model's mass and at
three times it, 900 steps: the step of the grasp, of the object passing 1 cm and 4 cm, and of the first lift.

    python docs/results/dynamics/horizon/heavy_lift_delay.py    (its output: heavy_lift_delay.txt)
"""
import numpy as np
from rs_panda_grasp import rollout, policies
from rs_panda_grasp.gym_env import make_task
T="teacher:limit_push=2.0,descend_funnel=4.0,lift_to=0.4,approach_height=0.03,descend_cone=0.6,max_speed=0.25,brake_deceleration=2.0,joint_acceleration_limit=4.0,upper_arm_roll_weight=0.1,forearm_roll_weight=0.2,shoulder_lift=true,funnel_ceiling=0.04,lift_speed=0.2"
for seed in (424392, 424421):
  for k in (1.0, 3.0):
    env=make_task("PandaGraspAnyObject",{"object_xy_range":[0.08,0.08],"joint_noise":0.02,"horizon":900,"object_mass_range":[k,k]})
    h=[]; g=[]
    ep=rollout.run_episode(env,policies.load(T),seed,on_step=lambda st: (h.append(st.info["object_height"]), g.append(st.info["grasped"])))
    h=np.array(h); first=lambda x: int(np.argmax(h>x)) if (h>x).any() else None
    print(seed, env.active_family, "mass x", k, "grasped from", int(np.argmax(g)), "height>1cm at", first(0.01), ">4cm at", first(0.04), "first success", ep.first_success)
    env.close()
