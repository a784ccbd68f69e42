# The first friction-trained smoothing stages (2026-12-21), kept as the record of what they ran: the
# recommended smoothing teacher without the funnel ceiling. They lost the 6 cm cube at the model's friction
# (seed 0: 177/200 on R, the cube 43/60); configs/recommended_friction.yaml adds funnel_ceiling 0.04.
# Trained as: python -m rs_panda_grasp.curriculum THIS --runs-dir /tmp/fr_runs --stages smoothing (and smoothing_seed1)
# The smoothing stage trained for an unknown grasp friction: configs/recommended.yaml's smoothing stage with
# the objects' and the fingers' sliding friction scaled every episode by a factor drawn log-uniformly in
# [0.1, 1] (task option grasp_friction_range), from each shipped redundancy stage, training seeds 0 and 1.
#   python -m rs_panda_grasp.curriculum configs/recommended_friction.yaml   (needs runs/recommended/redundancy,
#   runs/recommended/seed_1/redundancy)
# Why: the stress test's tenth of the grasp friction took the shipped smoothing stage on R from 196/200 to
# 153/200 (the cylinder 24/56, every miss grasped and not lifted), while its own teacher lifts 58/60 there
# (evaluate "teacher:..." --perturb grasp_friction_scale=0.1, 60 episodes, seeds 424242+): the loss is the
# policy's, which never saw a slippery grasp. A real cell's pads and objects are not the model's.
# Everything else is the recommended stage's: the same teacher, weights, budget (493k env steps) and selection.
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
        {limit_push: 2.0, descend_funnel: 4.0, lift_to: 0.4, approach_height: 0.03, descend_cone: 0.6, max_speed: 0.25, brake_deceleration: 2.0, joint_acceleration_limit: 4.0, lift_speed: 0.2, upper_arm_roll_weight: 0.1, forearm_roll_weight: 0.2, shoulder_lift: true}
  - name: smoothing_seed1
    start_from: runs/recommended/seed_1/redundancy
    seed: 1
    pretrain: {teacher: *smoothing_teacher}
