# PROBE (docs/measurements.md, "A smoothing teacher faster far from its target"): configs/recommended.yaml with the smoothing
# stage's teacher allowed 1.5 m/s per m of distance above its 0.25 m/s top speed far from its target (far_speed_gain: 1.5).
#   python -m rs_panda_grasp.curriculum docs/results/recommended/far_speed/config.yaml [--seed 1] --stages smoothing --runs-dir RUNS
#   (RUNS/recommended/[seed_1/]redundancy: copies of the shipped stages)
# Recommended: one robust base policy for every Table 1 object, position and start, then the paper's
# fine-tuning curriculum (redundancy, smoothing, obstacles), each stage warm-started from the one before.
#   python -m rs_panda_grasp.curriculum configs/recommended.yaml              (output: runs/recommended/)
#   python -m rs_panda_grasp.curriculum configs/recommended.yaml --seed 1 --stages base   (second seed)
# Departures from the paper (configs/full.yaml stays the paper's), each with its reason:
#   * env PandaGraspAnyObject: the object family (6 cm cube, 4 cm cube, cylinder, screwdriver) is drawn
#     per episode, its position uniform in +-11 cm (the robust distribution R is +-8 cm), 2% joint noise:
#     the shipped practical_anneal policy, trained on one fixed start, lifted 1/40 on R and 0/40 on the
#     other objects (issue 8), i.e. it replayed one trajectory. +-11 cm rather than +-9 cm so that R lies
#     inside the training positions, not at their edge: the +-9 cm base's misses on the 6 cm cube sat at
#     R's -x and -y edges, in starts the teacher lifts; 200 episodes from q0 (seeds 424242-424441),
#     training seeds 0 / 1, 6 cm cube on R: +-9 cm 93% / 89.5%, +-11 cm 96.5% / 97% (a replicate of the
#     +-11 cm runs, after the cylinder's contact fix: 92.5% / 94%; docs/measurements.md);
#   * pretrain (training/pretrain.py): the actor starts as a DAgger clone of the scripted grasp and the
#     critic as a fit of its returns: with the paper's random start and the reverse curriculum, a probe on
#     R lifted from q0 in ~3% of training episodes after 2.3M steps (FACTS.md); a 90-episode clone alone
#     lifted 26/40 on R (deterministic, seeds 424242+), a 6 x 100-episode one 96/100 (runs/recommended_lr1e-4,
#     checkpoints/step_0, seeds 424242-424341);
#   * networks 256-256 (Table 4: policy 64-64, value 128-128): one policy for four objects and a value of
#     returns up to ~500. A 512-512 policy (seed 2, paired, docs/measurements.md): clone 85.5% -> 90.5% on the
#     6 cm cube on R, the selected base 92% -> 93.5%, the nominal cube with noise 93.5% -> 96.5%: inside the
#     intervals, both below the targets, so not adopted;
#   * PPO rollouts of 19,200 steps (2 episodes per env) in batches of 2,400, 5 epochs (40 minibatch
#     updates), lr 1e-4, ent_coef 0, target_kl 0.02 (Table 4: 1,800-step rollouts, batch 512, 60 updates,
#     3e-4, 1e-4, none): measured from the cloned policy, Table 4's rollouts at lr 1e-4 took the training
#     success from 94-100% to 0 within 110k steps (runs/recommended_lr1e-4), and still lost it at lr 3e-5
#     (~45% at 100k) and partly at 3e-6; with 19,200-step rollouts at lr 1e-4 it stayed at 75-100% over
#     270k steps. 60 updates on 3 episodes' worth of samples fit the noise of their advantages;
#   * fine-tuning stages: observation statistics frozen (normalize.update: false) and GAE lambda 0.99
#     (Table 4: 0.95). Measured from the clone, training success over 5 x 48k-step windows: updating
#     statistics, lambda 0.95 (the base stage's PPO phase): 0.95 0.86 0.80 0.81 0.76, and its checkpoints
#     lifted 63-70% deterministically against the clone's 90% (so select: best kept the clone as the
#     base); frozen statistics: 0.95 0.94 0.90 0.93 0.85; lambda 0.99: 0.96 0.96 0.93 0.93. Both keep
#     the policy's inputs as the clone learned them and credit the delayed lift;
#   * policy squash: env (train.py TanhActions): the paper's tanh-squashed Gaussian, with the pre-tanh
#     sample stored and squashed on the way to the env, so PPO's ratio needs no atanh: with SB3's
#     squashed distribution a first run of this config, whose cloned gripper mean had run to 38,
#     overflowed (approx_kl inf) at its first update and lost every lift within 100k steps;
#   * obstacle stage: DAgger (4 x 100 episodes, the warm-started policy acting) before its PPO steps, on
#     any object over R's positions with the paper's two cylinders around it in 3 episodes of 4
#     (PandaGraspAnyObjectObstacles): PPO alone from the base left 5/100 episodes with a collision on the
#     paper's scene, DAgger alone 10/200, DAgger then PPO 3/200; trained on the paper's scene alone it
#     kept that scene (200/200, no collision) but lifted only 73% / 59% of any object on R (README,
#     docs/measurements.md);
#   * lift_height reward 2.0 (ours, as in practical_anneal): the paper pays nothing between grasping and
#     the 0.1 m success height.
# Everything else (controller, gains, 46-dim state, Eq. 1-7 terms, 600-step episodes, gamma, lambda,
# clip, batch 512, rollout 1,800 steps) is the paper's.
run: recommended
defaults:
  env: PandaGraspAnyObject
  env_options:
    horizon: 600
    object_xy_range: [0.11, 0.11]
    joint_noise: 0.02
    reward: {lift_height: 2.0}
  n_envs: 16
  policy: {pi: [256, 256], vf: [256, 256], log_std_init: -1.5, squash: env}
  ppo: {learning_rate: 1.0e-4, ent_coef: 0.0, target_kl: 0.02, rollout_steps: 19200, batch_size: 2400, n_epochs: 5}
  checkpoint_every: 100000
  eval_episodes: 30
  select: best
stages:
  - name: base
    timesteps: 300000
    # teacher limit_push 2.0: the script pushes joints out of the limit band (scripted.py); measured on
    # the cube on R, 40 episodes (seeds 424242+): band 17.4% -> 4.1% of steps, lifts 36/40 -> 39/40
    # Not levers (docs/measurements.md): 16 rounds instead of 8 (cube on R 92% / 84.5%), drawing the
    # 6 cm cube twice as often (93.5% / 92.5%, but the nominal cube with noise 92.5%: a wash).
    # 15 fitting epochs a round (the default): 40 did not help. Cube on R / nominal cube with 2% noise,
    # 200 episodes (seeds 424242+), training seeds 0 and 1: 15 epochs 90% 92% / 95% 94%; 40 epochs
    # 88% 90% / 90% 94% (and 10 min more per seed); one probe at 30 epochs 94% / 96% (seed 0)
    # teacher descend_funnel 4.0: on tall objects (the 6 cm cube) the hand holds its height while it is
    # off the object's axis; the teacher (200 episodes) on the nominal cube with noise 194 -> 200, the
    # cube on R 192 -> 198; the base trained with it, seeds 0 / 1: nominal cube with noise 99.5% / 98%
    # (was 95% / 94%), cube on R 93% / 89.5% (was 90% / 92%); docs/measurements.md
    # mean_rounds 4: the last 4 of the 8 DAgger rounds the policy acts by its mean (as evaluation runs it),
    # so DAgger labels the states the deterministic policy visits, among them those it stalls in.
    # 200 episodes from q0 (seeds 424242-424441), training seeds 0 / 1, 6 cm cube on R and nominal cube
    # with 2% noise: no mean rounds 93.5% 88.5% / 99.5% 94%; mean_rounds 2 95% 94.5% / 96.5% 99% (seeds 2, 3:
    # 99.5% 98% / 100% 99%); mean_rounds 4 95.5% 97.5% / 98% 99% (seeds 2, 3: 97% 95% / 98% 93.5%).
    # Over the four seeds 4 rounds are not better than 2 (cube on R 96.25% vs 96.75%, nominal cube 97.1% vs
    # 98.6%); three of four runs meet every base target with 4, two with 2. Kept at 4: the shipped chain
    # was trained with it (docs/measurements.md).
    # workers 2: DAgger's episodes in 2 processes (1.42-1.44x on 2 cores), each episode's noise from its
    # own seed, so the dataset does not depend on the worker count (for 2 or more). The shipped bases were
    # trained with 2; workers 1 (the default) draws the noise from one stream, a different dataset. Before mean
    # rounds, two bases trained with 2 workers lifted the 6 cm cube on R 93.5% / 88.5%, within the
    # recipe's spread at the time (docs/measurements.md).
    # Not levers (docs/measurements.md): 1.2M PPO steps (6 cm cube on R, mean_rounds 2, seeds 0-3: 195 /
    # 194 / 185 / 189 of 200 against 190 / 189 / 199 / 196 at 300k); choosing the checkpoint on 100
    # episodes of the 6 cm cube on R (selection section); a sampling std of 0.1 instead of 0.22 (log_std
    # -2.3; seeds 0 / 1: 95% 94% / 98% 99%); DAgger revisiting the starts it failed on (pretrain.revisit_failures 30,
    # seeds 2, 4, 5, 6: 6 cm cube on R 94.75% against the same seeds' 94.25%, nominal with noise 96.5% against 96.25%);
    # a teacher closing within 1.5 cm of its grasp point instead of 2 (close_radius 0.015, seeds 2 / 6: cube on R
    # 176 / 188, nominal with noise 182 / 187 of 200, against 184 / 185 and 187 / 187: the student grasps lower, then
    # stalls above the cube instead).
    pretrain: {rounds: 8, episodes_per_round: 100, mean_rounds: 4, workers: 2, teacher: {limit_push: 2.0, descend_funnel: 4.0}}
    ppo: {gae_lambda: 0.99}        # as the fine-tuning stages: see the header
    normalize: {update: false}
  - name: redundancy
    start_from: base
    # DAgger first, as the obstacle stage (warm start: the policy acts, the teacher labels), with a teacher
    # that lifts to 0.12 m above rest instead of 0.18 (success is 0.1 m): the long lift straightened the
    # elbow into its band. The teacher, any object on R, 100 episodes (docs/measurements.md): band 4.1% ->
    # 2.9% (floor 2.5%), 100/100. PPO alone from the base moved the band 4.4% -> 4.2% (307k steps).
    # A teacher that also lifts with the shoulder and pushes from 25% of the range takes the stage to the
    # band's floor, no episode bringing a joint back into its band (configs/recommended_redundancy_floor.yaml);
    # the chain retrained from it lost the smoothing stage's task keep on seed 0 (92%), so it is not this chain's.
    # Budget: 5 + 400 episodes of 600 steps + 249,600 PPO steps = 493k (the issue: <= 0.5M).
    pretrain: {rounds: 4, episodes_per_round: 100, teacher: {limit_push: 2.0, descend_funnel: 4.0, lift_to: 0.12}}
    timesteps: 240000
    env_options: {reward: {joint_limits: 1.0}}
    ppo: {gae_lambda: 0.99}        # fine-tuning stages: see the header
    normalize: {update: false}
  - name: smoothing
    start_from: redundancy
    # DAgger from the smoothest teacher that still lifts (docs/measurements.md, "The smoothness-speed
    # frontier", "A lift with the shoulder alone"): braking at 2 m/s^2 onto each target, joint
    # accelerations within 4 rad/s^2, 0.25 m/s, a 3 cm approach height entered early (descent cone 0.6),
    # the two roll joints weighted down (0.1, 0.2) in the hand's least squares, and a lift at 0.2 m/s by
    # the shoulder alone that runs on towards 0.4 m (never stopping within the episode); any object on R,
    # 100 episodes: 96/100, mean |qddot| 0.297, torque smoothness 0.061. The whole arm lifting at 0.16 m/s
    # towards 0.2 m (this stage's teacher before): 95/100, 0.341, 0.062; the teacher before that: 99/100,
    # 0.444, 0.087. PPO alone from the base moved |qddot| 0.682 -> 0.669.
    # Smoothness weight 3.0 (0.5 elsewhere): from the teacher's clone PPO trades smoothness for lifts,
    # and the weight sets the rate. Any object on R, 200 episodes (seeds 424242-424441), training seeds
    # 0 / 1, mean |qddot| as a share of the base's: 2.0: 198/200 47.9%, 195/200 50.2% (over 50%);
    # 3.0: 196/200 47.0%, 195/200 47.6%; 4.0: 195/200 46.3%, 193/200 47.6%, and its shipped runs (until
    # 2026-12-20) 197/200 48.4%, 190/200 47.3% (seed 1 over 1,000 episodes: 92.0%); the clone itself
    # (seed 0, 100 episodes): 88/100, 45%. 3.0 lifts as 2.0 does and is as smooth as 4.0
    # (docs/measurements.md, "A smoothness weight of 3.0"). From the previous
    # teacher's clone (100 episodes): 0.5: 98/100 0.361, 97/100 0.380; 2.0: 100/100 0.349, 96/100 0.362;
    # 4.0 (seed 0): 92/100 0.346; 8.0 (seed 0, last weights): 86/100 0.360 (docs/measurements.md).
    pretrain:
      rounds: 4
      episodes_per_round: 100
      teacher:
        {limit_push: 2.0, descend_funnel: 4.0, lift_to: 0.4, approach_height: 0.03, descend_cone: 0.6, max_speed: 0.25, brake_deceleration: 2.0, joint_acceleration_limit: 4.0, lift_speed: 0.2, upper_arm_roll_weight: 0.1, forearm_roll_weight: 0.2, shoulder_lift: true, far_speed_gain: 1.5}
    timesteps: 240000
    env_options: {reward: {joint_limits: 1.0, smoothness: 3.0}}
    ppo: {gae_lambda: 0.99}
    normalize: {update: false}
  - name: obstacles
    start_from: smoothing
    # Trained on every object over R's positions, the two cylinders of the paper's scene around the
    # object in 3 episodes of 4 and parked off the table in the rest (PandaGraspAnyObjectObstacles); the
    # 6 cm cube, the paper's obstacle object, drawn in half the episodes. Trained on the paper's scene
    # alone (the cube at its nominal spot, xy range 0), this stage kept the obstacle scene (200/200, no
    # collision) but lifted 73% / 59% (seeds 0 / 1) of any object on R without obstacles: DAgger at one
    # spot overwrote the lift elsewhere (the misses held the object and never lifted it).
    env: PandaGraspAnyObjectObstacles
    # DAgger on the stage's scene first (training/pretrain.py, warm start: the policy acts, the teacher
    # labels): PPO alone from the previous base left 5/100 episodes with a collision (target 0 in 200);
    # the teacher, which comes straight down on the object, lifts 40/40 on the paper's scene with none
    # (seeds 424242+), and any object on R with the cylinders 99/100, 7 with a touch of the hand's housing
    # (the low objects, whose grasp brings the housing down between the cylinders).
    # Budget: 5 + 400 episodes of 600 steps + 249,600 PPO steps = 493k (the issue: <= 0.5M).
    pretrain:
      rounds: 4
      episodes_per_round: 100
      teacher: {limit_push: 2.0, descend_funnel: 4.0, lift_to: 0.13, approach_height: 0.05, max_speed: 0.25, brake_deceleration: 2.0, joint_acceleration_limit: 6.0}
    timesteps: 240000
    env_options:
      object_xy_range: [0.11, 0.11]
      objects: [cube, cube, cube, small_cube, cylinder, screwdriver]
      obstacle_probability: 0.75
      reward: {joint_limits: 1.0, smoothness: 0.5, collision: 5.0}
    # Checkpoints scored on 100 episodes of any object on R with the cylinders always there (selection
    # seeds, not the evaluation's): the scene that holds both of the stage's claims, where touches tell
    # checkpoints apart. Measured, 200 episodes (seeds 424242-424441), training seeds 0 / 1: scored on 30
    # episodes of the training scene, seed 1 took step_211200: the paper's scene 199/200 with 1 collision
    # episode, any object on R 199/200, with the cylinders 21/200 episodes with a touch; scored here it
    # takes step_0 (DAgger alone; PPO added touches on this scene, 96% -> 89-92% clean lifts): 200/200 with
    # none, 197/200, 10/200. Seed 0 keeps its last weights either way: 200/200 with none, 200/200, 5/200.
    selection: {episodes: 100, env_options: {objects: [cube, small_cube, cylinder, screwdriver], object_xy_range: [0.08, 0.08], obstacle_probability: 1.0}}
    ppo: {gae_lambda: 0.99}
    normalize: {update: false}
