# practical.yaml with the reverse curriculum handed over to the task's own start: the base stage
# begins with 80% of its episodes warm-started from a scripted-grasp state (0-400 scripted steps)
# and anneals that probability linearly to 0 by its last step, so that it ends training on the
# distribution it is evaluated on (q0). Fine-tuning stages start every episode at q0.
# Measured side by side with practical.yaml (constant 0.5): see README, "Learnability".
#
#   python -m rs_panda_grasp.curriculum configs/practical/practical_anneal.yaml   (output: runs/practical_anneal/)
run: practical_anneal
defaults:
  env: PandaGraspCube
  env_options:
    horizon: 600
    reward: {lift_height: 2.0}     # added to the paper's baseline weights
  n_envs: 16
  checkpoint_every: 250000
  eval_episodes: 10
stages:
  - name: base
    timesteps: 3000000
    env_options: {scripted_start: 0.8}
    scripted_start_final: 0.0
  - name: redundancy
    start_from: base
    timesteps: 500000
    env_options: {reward: {joint_limits: 1.0}}
  - name: smoothing
    start_from: redundancy
    timesteps: 500000
    env_options: {reward: {joint_limits: 1.0, smoothness: 1.0}}
  - name: obstacles
    start_from: smoothing
    env: PandaGraspObstacles
    timesteps: 500000
    env_options: {reward: {joint_limits: 1.0, smoothness: 1.0, collision: 5.0}}
