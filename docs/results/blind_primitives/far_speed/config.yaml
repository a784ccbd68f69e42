# PROBE (docs/measurements.md, "A smoothing teacher faster far from its target"): configs/recommended_blind_primitives.yaml
# with the smoothing teacher allowed 1.5 m/s per m of distance above its 0.25 m/s top speed far from its target (far_speed_gain: 1.5).
#   python -m rs_panda_grasp.curriculum docs/results/blind_primitives/far_speed/config.yaml [--seed K] --stages smoothing --runs-dir RUNS
#   (RUNS/recommended_blind_primitives/[seed_K/]redundancy: copies of the shipped stages)
# The two base variants together: configs/recommended.yaml's base recipe trained blind to the object's orientation
# (configs/recommended_no_object_orientation.yaml) on the Table 1 objects plus the three primitive shapes
# (configs/recommended_primitives.yaml), with the 6 cm cube drawn twice as often as each other object.
#   python -m rs_panda_grasp.curriculum configs/recommended_blind_primitives.yaml [--seed 1]
# output: runs/recommended_blind_primitives/{base,redundancy,smoothing,obstacles}/ (results: docs/generalisation.md "Objects the policy
# never met")
# Why each part, measured on 200 episodes on R (seeds 424242+, README):
#   blind        the state's object quaternion reads upright: the held-out screwdriver 200 / 200 (seeds 0 / 1) against
#                the leave-one-out bases' 149 / 126, and the rolling ball of PandaGraspNovelObject 46 of 46; but the
#                tall cylinder stays at 10-21 of 37.
#   primitives   the tall cylinder 36 of 37 on both seeds; but the 6 cm cube fell to 170 on R and 166 at its nominal
#                spot with 2% joint noise (shipped base 191 / 196).
#   cube x2      `objects` is drawn uniformly per episode, so a family listed twice is drawn twice as often: the 6 cm
#                cube gets 2/8 of the episodes, the shipped base's 1/4, and each other object 1/8.
# Same budget and recipe as the shipped base (DAgger 8 rounds of 100 episodes, PPO 300k steps), and then configs/
# recommended.yaml's three fine-tuning stages as they are there (teachers, weights, budgets, selection), each blind as
# the base, redundancy and smoothing on this base's scene and mix, the obstacle stage on recommended.yaml's obstacle
# scene (PandaGraspAnyObjectObstacles holds the Table 1 objects only). Their teachers on this scene and mix, on R,
# 100 episodes (seeds 777+): redundancy's 100/100, smoothing's 98/100 (recommended.yaml's: 100/100 and 96/100 on
# Table 1).
run: recommended_blind_primitives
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
  - name: base
  # The fine-tuning stages' DAgger as in recommended.yaml: the policy acts from the first round, one worker.
  - name: redundancy
    start_from: base
    pretrain: {rounds: 4, episodes_per_round: 100, mean_rounds: 0, workers: 1, teacher: {limit_push: 2.0, descend_funnel: 4.0, lift_to: 0.12}}
    timesteps: 240000
    env_options: {reward: {joint_limits: 1.0}}
  - name: smoothing
    start_from: redundancy
    pretrain:
      rounds: 4
      episodes_per_round: 100
      mean_rounds: 0
      workers: 1
      teacher:
        {limit_push: 2.0, descend_funnel: 4.0, lift_to: 0.4, approach_height: 0.03, descend_cone: 0.6, max_speed: 0.25, brake_deceleration: 2.0, joint_acceleration_limit: 4.0, lift_speed: 0.2, upper_arm_roll_weight: 0.1, forearm_roll_weight: 0.2, shoulder_lift: true, far_speed_gain: 1.5}
    timesteps: 240000
    env_options: {reward: {joint_limits: 1.0, smoothness: 3.0}}
  - name: obstacles
    start_from: smoothing
    env: PandaGraspAnyObjectObstacles
    pretrain:
      rounds: 4
      episodes_per_round: 100
      mean_rounds: 0
      workers: 1
      teacher: {limit_push: 2.0, descend_funnel: 4.0, lift_to: 0.13, approach_height: 0.05, max_speed: 0.25, brake_deceleration: 2.0, joint_acceleration_limit: 6.0}
    timesteps: 240000
    env_options:
      object_xy_range: [0.11, 0.11]
      objects: [cube, cube, cube, small_cube, cylinder, screwdriver]
      obstacle_probability: 0.75
      reward: {joint_limits: 1.0, smoothness: 0.5, collision: 5.0}
    selection: {episodes: 100, env_options: {objects: [cube, small_cube, cylinder, screwdriver], object_xy_range: [0.08, 0.08], obstacle_probability: 1.0}}
