# The recommended obstacle stage trained for a camera's calibration offset: configs/recommended.yaml's obstacle stage (its DAgger teacher, scene, weights, budget and selection) with the observed object position off by a per-episode offset in +-10 mm (x, y), from each seed's shipped smoothing stage, training seeds 0 and 1.
#   python -m rs_panda_grasp.curriculum configs/recommended_calibration.yaml   (needs runs/recommended/smoothing and
#   runs/recommended/seed_1/smoothing; output: runs/recommended_calibration/obstacles, obstacles_seed1)
# Why: under `stress`, a 10 mm calibration offset (`--perturb object_position_bias=0.01`) is, after a tenth of the
# grasp friction, where the chain's last stages lose the most: 199 -> 192 and 197 -> 185 of 200 on R (README,
# "Running a policy on a real Panda"). The option `observation_errors` (gym front end, rs_panda_grasp/gym_env.py)
# draws the offset exactly as evaluation's --perturb does and shifts only what the policy reads: the reward,
# success and the DAgger teacher read the true state, so DAgger labels each perceived state with the action for the
# real object. The checkpoints are scored on the true observations (selection builds the task without it).
# Measured, 200 episodes (seeds 424242-424441), seeds 0 / 1 (docs/results/calibration/, README "Running a policy on
# a real Panda"): not a lever. R with the 10 mm offset 179 / 184 (shipped 192 / 185), R 193 / 192 (199 / 197), the
# paper's scene 195 / 185, collisions in 0 / 8 episodes (200 / 200, 0 / 0): the teacher's labels are for the real
# object, which the policy cannot see. Kept as a record; the chain's obstacle stages stay recommended.yaml's.
run: recommended_calibration
defaults:
  env: PandaGraspAnyObjectObstacles
  env_options:
    horizon: 600
    object_xy_range: [0.11, 0.11]
    joint_noise: 0.02
    objects: [cube, cube, cube, small_cube, cylinder, screwdriver]
    obstacle_probability: 0.75
    observation_errors: {object_position_bias: 0.01}
    reward: {lift_height: 2.0, joint_limits: 1.0, smoothness: 0.5, collision: 5.0}
  n_envs: 16
  policy: {pi: [256, 256], vf: [256, 256], log_std_init: -1.5, squash: env}
  ppo: {learning_rate: 1.0e-4, ent_coef: 0.0, target_kl: 0.02, rollout_steps: 19200, batch_size: 2400, n_epochs: 5, gae_lambda: 0.99}
  normalize: {update: false}
  checkpoint_every: 100000
  eval_episodes: 30
  select: best
  pretrain:
    rounds: 4
    episodes_per_round: 100
    teacher: {limit_push: 2.0, descend_funnel: 4.0, lift_to: 0.13, approach_height: 0.05, max_speed: 0.25, brake_deceleration: 2.0, joint_acceleration_limit: 6.0}
  timesteps: 240000
  selection: {episodes: 100, env_options: {objects: [cube, small_cube, cylinder, screwdriver], object_xy_range: [0.08, 0.08], obstacle_probability: 1.0}}
stages:
  - name: obstacles
    start_from: runs/recommended/smoothing
  - name: obstacles_seed1
    start_from: runs/recommended/seed_1/smoothing
    seed: 1
