# configs/recommended_blind_primitives.yaml's smoothing stage, key for key, trained again from the shipped seed-0
# redundancy stage (runs/recommended_blind_primitives/redundancy) with other training seeds: is that chain's seed-0
# smoothing stage (190 of 200 any object on R, 94.7% over 1,000 episodes) a low draw of the stage, or its start's?
#   python -m rs_panda_grasp.curriculum docs/results/blind_primitives/smoothing_retrain/config.yaml --seed K --runs-dir RUNS
run: blind_primitives_smoothing_retrain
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
stages:
  - name: smoothing
    start_from: runs/recommended_blind_primitives/redundancy   # the shipped seed-0 redundancy stage
    pretrain:
      rounds: 4
      episodes_per_round: 100
      mean_rounds: 0
      workers: 1
      teacher:
        {limit_push: 2.0, descend_funnel: 4.0, lift_to: 0.4, approach_height: 0.03, descend_cone: 0.6, max_speed: 0.25, brake_deceleration: 2.0, joint_acceleration_limit: 4.0, lift_speed: 0.2, upper_arm_roll_weight: 0.1, forearm_roll_weight: 0.2, shoulder_lift: true}
    timesteps: 240000
    env_options: {reward: {joint_limits: 1.0, smoothness: 3.0}}
