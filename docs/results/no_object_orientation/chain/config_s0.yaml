# Probe (2026-12-24): does blindness to the object's orientation cost the smoothing stage its task? recommended.yaml's
# redundancy and smoothing stages, as they are there, trained from the blind base of
# configs/recommended_no_object_orientation.yaml (seed 0, shipped in runs/recommended_no_object_orientation/base), blind as that base.
# The blind-primitives chain's smoothing stages kept 189 / 198 / 190 of 200 on R, recommended.yaml's 191-196.
#   python -m rs_panda_grasp.curriculum docs/results/no_object_orientation/chain/config_s0.yaml --runs-dir /tmp/blind_chain --seed 0
run: blind_chain_probe
defaults:
  env: PandaGraspAnyObject
  env_options:
    horizon: 600
    object_xy_range: [0.11, 0.11]
    joint_noise: 0.02
    reward: {lift_height: 2.0}
    observe_object_orientation: false
  n_envs: 16
  policy: {pi: [256, 256], vf: [256, 256], log_std_init: -1.5, squash: env}
  ppo: {learning_rate: 1.0e-4, ent_coef: 0.0, target_kl: 0.02, rollout_steps: 19200, batch_size: 2400, n_epochs: 5, gae_lambda: 0.99}
  normalize: {update: false}
  checkpoint_every: 100000
  eval_episodes: 30
  select: best
stages:
  - name: redundancy
    start_from: runs/recommended_no_object_orientation/base
    pretrain: {rounds: 4, episodes_per_round: 100, teacher: {limit_push: 2.0, descend_funnel: 4.0, lift_to: 0.12}}
    timesteps: 240000
    env_options: {reward: {joint_limits: 1.0}}
  - name: smoothing
    start_from: redundancy
    pretrain:
      rounds: 4
      episodes_per_round: 100
      teacher:
        {limit_push: 2.0, descend_funnel: 4.0, lift_to: 0.4, approach_height: 0.03, descend_cone: 0.6, max_speed: 0.25, brake_deceleration: 2.0, joint_acceleration_limit: 4.0, lift_speed: 0.2, upper_arm_roll_weight: 0.1, forearm_roll_weight: 0.2, shoulder_lift: true}
    timesteps: 240000
    env_options: {reward: {joint_limits: 1.0, smoothness: 3.0}}
