# The smoothing stage trained for an unknown grasp friction: configs/recommended.yaml's smoothing stage with
# the objects' and the fingers' sliding friction scaled every episode by a factor drawn log-uniformly in
# [0.1, 1] (task option grasp_friction_range), and the teacher's descent funnel capped 4 cm above the grasp
# point (funnel_ceiling 0.04), from each shipped redundancy stage, training seeds 0 and 1.
#   python -m rs_panda_grasp.curriculum configs/recommended_friction.yaml   (needs runs/recommended/redundancy,
#   runs/recommended/seed_1/redundancy; output, shipped: runs/recommended_friction/)
# Why: the stress test's tenth of the grasp friction took the shipped smoothing stages on R from 196 / 195 of
# 200 to 153 / 135 (every miss grasped and not lifted, the cylinder worst), while their own teacher lifts
# 58/60 there (evaluate "teacher:..." --perturb grasp_friction_scale=0.1, 60 episodes): the loss is the
# policy's, which never met a slippery grasp. A real cell's pads and objects are not the model's.
# Measured, any object on R, 200 episodes (seeds 424242-424441), seeds 0 / 1, at the model's friction, 0.3x
# and 0.1x (docs/results/friction/, docs/real_cell.md "Training for the friction"): shipped 196 / 195, 185 / 180,
# 153 / 135; this config 196 / 192, see the README for the rest; the same without the funnel ceiling
# (docs/results/friction/first/) 177 / 190, 181 / 190, 168 / 158: it lost the 6 cm cube at the model's
# friction (seed 0 43/60), tipped over by the descent, which the ceiling keeps off its edge.
# Everything else is the recommended stage's: the teacher otherwise, weights, budget (493k env steps), selection.
run: recommended_friction
defaults:
  env: PandaGraspAnyObject
  env_options:
    horizon: 600
    object_xy_range: [0.11, 0.11]
    joint_noise: 0.02
    grasp_friction_range: [0.1, 1.0]
    reward: {lift_height: 2.0, joint_limits: 1.0, smoothness: 3.0}
  n_envs: 16
  policy: {pi: [256, 256], vf: [256, 256], log_std_init: -1.5, squash: env}
  ppo: {learning_rate: 1.0e-4, ent_coef: 0.0, target_kl: 0.02, rollout_steps: 19200, batch_size: 2400, n_epochs: 5, gae_lambda: 0.99}
  normalize: {update: false}     # as the recommended fine-tuning stages (see configs/recommended.yaml)
  checkpoint_every: 100000
  eval_episodes: 30
  select: best
  pretrain: {rounds: 4, episodes_per_round: 100}
  timesteps: 240000
stages:
  - name: smoothing
    start_from: runs/recommended/redundancy
    pretrain:
      teacher: &smoothing_teacher
        {limit_push: 2.0, descend_funnel: 4.0, lift_to: 0.4, approach_height: 0.03, descend_cone: 0.6, max_speed: 0.25, brake_deceleration: 2.0, joint_acceleration_limit: 4.0, lift_speed: 0.2, upper_arm_roll_weight: 0.1, forearm_roll_weight: 0.2, shoulder_lift: true, funnel_ceiling: 0.04}
  - name: smoothing_seed1
    start_from: runs/recommended/seed_1/redundancy
    seed: 1
    pretrain: {teacher: *smoothing_teacher}
