# practical_anneal.yaml with the paper's reach term r_d = 1 - tanh(d) instead of the authors'
# 1 - tanh(10 d). Why: from q0 (21 cm from the cube) policies trained with tanh(10 d) and warm
# starts moved 0.15 m towards the cube and then drifted ~1 m away, where tanh(10 d) is flat
# (r_d < 0.002 beyond 0.35 m) and the only reward left is 0.1 for an open gripper. tanh(d) keeps
# a gradient towards the cube from anywhere in the workspace. Base stage 2.5M steps.
#
#   python -m rs_panda_grasp.curriculum configs/practical/practical_reach1.yaml   (output: runs/practical_reach1/)
run: practical_reach1
defaults:
  env: PandaGraspCube
  env_options:
    horizon: 600
    reward: {lift_height: 2.0}     # added to the paper's baseline weights
    distance_scale: 1.0            # the paper's r_d = 1 - tanh(d): a gradient towards the cube from anywhere
  n_envs: 16
  checkpoint_every: 250000
  eval_episodes: 10
stages:
  - name: base
    timesteps: 2500000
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
