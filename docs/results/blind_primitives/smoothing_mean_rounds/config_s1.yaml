# Probe (2026-12-22): configs/recommended_blind_primitives.yaml's smoothing stage again from its shipped seed 1 redundancy
# stage, with its last two DAgger rounds acted by the policy's mean (mean_rounds: 2, as the base's mean_rounds: 4), so
# that the teacher labels the states the deterministic policy reaches; everything else the same.
#   python -m rs_panda_grasp.curriculum docs/results/blind_primitives/smoothing_mean_rounds/config_s1.yaml --runs-dir /tmp/probe_runs
run: recommended_blind_primitives_smoothing_mean_rounds_seed1
defaults:
  env: PandaGraspPrimitives
  env_options:
    horizon: 600
    object_xy_range: [0.11, 0.11]
    joint_noise: 0.02
    reward: {lift_height: 2.0}
    observe_object_orientation: false
    objects: [cube, cube, small_cube, cylinder, screwdriver, tall_box, thin_cylinder, bar]
  n_envs: 16
  policy: {pi: [256, 256], vf: [256, 256], log_std_init: -1.5, squash: env}
  ppo: {learning_rate: 1.0e-4, ent_coef: 0.0, target_kl: 0.02, rollout_steps: 19200, batch_size: 2400, n_epochs: 5, gae_lambda: 0.99}
  normalize: {update: false}
  checkpoint_every: 100000
  eval_episodes: 30
  select: best
  timesteps: 300000
  pretrain: {rounds: 8, episodes_per_round: 100, mean_rounds: 4, workers: 2, teacher: {limit_push: 2.0, descend_funnel: 4.0}}
  seed: 1
stages:
  - name: smoothing
    start_from: runs/recommended_blind_primitives/seed_1/redundancy
    pretrain:
      rounds: 4
      episodes_per_round: 100
      mean_rounds: 2
      workers: 1
      teacher:
        {limit_push: 2.0, descend_funnel: 4.0, lift_to: 0.4, approach_height: 0.03, descend_cone: 0.6, max_speed: 0.25, brake_deceleration: 2.0, joint_acceleration_limit: 4.0, lift_speed: 0.2, upper_arm_roll_weight: 0.1, forearm_roll_weight: 0.2, shoulder_lift: true}
    timesteps: 240000
    env_options: {reward: {joint_limits: 1.0, smoothness: 3.0}}
