# docs/results/blind_cube2/config.yaml with the smoothing teacher allowed 1.5 m/s per m of distance above its
# 0.25 m/s top speed far from its target (`far_speed_gain: 1.5`): on 100 6 cm cubes on R it lifts 93 instead of 89
# at mean abs(qddot) 0.313 instead of 0.305; on any Table 1 object 97 instead of 96, 0.306 instead of 0.297.
#   python -m rs_panda_grasp.curriculum docs/results/blind_cube2/far_speed/config.yaml [--seed 1] --stages smoothing --runs-dir RUNS
#   (RUNS/recommended_blind_cube2/[seed_1/]redundancy: copies of the shipped stages)
# configs/recommended_no_object_orientation.yaml's base (recommended.yaml's, blind to the object's orientation) with
# the 6 cm cube drawn twice as often, as the blind-primitives recipe draws it, but without its three primitive shapes.
# Which part steadies the blind-primitives recipe (six of seven runs meet every base target)? Blindness alone meets
# them in four of six runs, the cube drawn twice reading the orientation in one of four (docs/measurements.md).
#   python -m rs_panda_grasp.curriculum docs/results/blind_cube2/config.yaml --seed K --runs-dir RUNS
# The fine-tuning stages are configs/recommended_blind_primitives.yaml's, key for key (its comments say why); they
# inherit this base's object mix. Bases for seeds 0 and 1 are shipped in runs/recommended_blind_cube2/.
run: recommended_blind_cube2
defaults:
  env: PandaGraspAnyObject
  env_options:
    horizon: 600
    object_xy_range: [0.11, 0.11]
    joint_noise: 0.02
    reward: {lift_height: 2.0}
    observe_object_orientation: false
    objects: [cube, cube, small_cube, cylinder, screwdriver]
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
