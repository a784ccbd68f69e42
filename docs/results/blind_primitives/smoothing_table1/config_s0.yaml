# Probe (2026-12-24): configs/recommended_blind_primitives.yaml's smoothing stage again from its shipped seed 0 redundancy
# stage, on the four Table 1 objects alone (PandaGraspAnyObject, still blind to the object's orientation) instead of the
# eight-object mix; everything else the same. Trained from the repository root with
#   python -m rs_panda_grasp.curriculum docs/results/blind_primitives/smoothing_table1/config_s0.yaml --runs-dir /tmp/probe_runs --seed 0
run: bp_smoothing_table1
defaults:
  env: PandaGraspPrimitives
  env_options:
    horizon: 600
    object_xy_range:
    - 0.11
    - 0.11
    joint_noise: 0.02
    reward:
      lift_height: 2.0
    observe_object_orientation: false
    objects:
    - cube
    - cube
    - small_cube
    - cylinder
    - screwdriver
    - tall_box
    - thin_cylinder
    - bar
  n_envs: 16
  policy:
    pi:
    - 256
    - 256
    vf:
    - 256
    - 256
    log_std_init: -1.5
    squash: env
  ppo:
    learning_rate: 0.0001
    ent_coef: 0.0
    target_kl: 0.02
    rollout_steps: 19200
    batch_size: 2400
    n_epochs: 5
    gae_lambda: 0.99
  normalize:
    update: false
  checkpoint_every: 100000
  eval_episodes: 30
  select: best
  timesteps: 300000
  pretrain:
    rounds: 8
    episodes_per_round: 100
    mean_rounds: 4
    workers: 2
    teacher:
      limit_push: 2.0
      descend_funnel: 4.0
stages:
- name: smoothing
  start_from: runs/recommended_blind_primitives/redundancy
  pretrain:
    rounds: 4
    episodes_per_round: 100
    mean_rounds: 0
    workers: 1
    teacher:
      limit_push: 2.0
      descend_funnel: 4.0
      lift_to: 0.4
      approach_height: 0.03
      descend_cone: 0.6
      max_speed: 0.25
      brake_deceleration: 2.0
      joint_acceleration_limit: 4.0
      lift_speed: 0.2
      upper_arm_roll_weight: 0.1
      forearm_roll_weight: 0.2
      shoulder_lift: true
  timesteps: 240000
  env_options:
    reward:
      joint_limits: 1.0
      smoothness: 3.0
    objects:
    - cube
    - small_cube
    - cylinder
    - screwdriver
  env: PandaGraspAnyObject
