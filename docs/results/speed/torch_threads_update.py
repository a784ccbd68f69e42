"""PPO update (model.train() on one rollout) with 1 and 2 torch threads, alternating, 8 repetitions each, for the
Table 4 networks (64-64 actor, 128-128 critic, batch 512, 15 epochs of a 1,792-step rollout) and the recommended
base's 256-256 networks at the same Table 4 PPO settings.

    OMP_NUM_THREADS=2 python docs/results/speed/torch_threads_update.py
"""
import time
import torch as th
from rs_panda_grasp.config import make_stage
from rs_panda_grasp.train import build_model, make_vec_env
for pi, vf, label in (([64,64],[128,128],"Table 4"), ([256,256],[256,256],"recommended")):
    stage = make_stage({"n_envs": 16, "policy": {"pi": pi, "vf": vf}})
    venv = make_vec_env(stage); model, _ = build_model(stage, venv)
    th.set_num_threads(1); model.learn(stage.n_steps() * 16)
    t = {1: [], 2: []}
    for rep in range(8):
        for n in (1, 2):
            th.set_num_threads(n); s = time.perf_counter(); model.train(); t[n].append(time.perf_counter() - s)
    print(label, "threads1 median %.3f best %.3f | threads2 median %.3f best %.3f" % (sorted(t[1])[4], min(t[1]), sorted(t[2])[4], min(t[2])), flush=True)
