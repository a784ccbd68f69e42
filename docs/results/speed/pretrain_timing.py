"""Time DAgger pretraining of a stage of configs/recommended.yaml, and fingerprint what it produced.

    OMP_NUM_THREADS=1 .venv/bin/python docs/results/speed/pretrain_timing.py STAGE_INDEX ROUNDS EPISODES [WORKERS]

One env (n_envs 1), the stage's teacher and policy, ROUNDS rounds of EPISODES episodes; prints the
actor loss of every round, the critic's loss, a hash of the final policy weights and the wall and
CPU seconds of ``pretrain``. Run on two commits, equal hashes prove the same result.
"""
import hashlib
import sys
import time

import torch as th
import yaml

from rs_panda_grasp.config import make_stage
from rs_panda_grasp.train import make_vec_env
from rs_panda_grasp.training import models
from rs_panda_grasp.training.pretrain import pretrain



def main() -> None:
    th.set_num_threads(1)
    index, rounds, episodes = (int(a) for a in sys.argv[1:4])
    workers = int(sys.argv[4]) if len(sys.argv) > 4 else 1  # pretrain.workers (collection in worker processes)
    cfg = yaml.safe_load(open("configs/recommended.yaml"))
    stage_cfg = cfg["stages"][index]
    overrides = {**cfg["defaults"], **{k: v for k, v in stage_cfg.items() if k not in ("name", "timesteps", "start_from")}}
    overrides["pretrain"] = {**stage_cfg["pretrain"], "rounds": rounds, "episodes_per_round": episodes}
    if workers > 1:
        overrides["pretrain"]["workers"] = workers
    overrides["n_envs"] = 1
    stage = make_stage(overrides)
    venv = make_vec_env(stage)
    model, vecnorm = models.build_model(stage, venv, None)
    wall, cpu = time.perf_counter(), time.process_time()
    result = pretrain(model, vecnorm, stage, log=lambda line: None)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    digest = hashlib.sha256(b"".join(p.detach().numpy().tobytes() for p in model.policy.parameters())).hexdigest()[:16]
    print(f"stage {stage_cfg['name']}: actor losses {[r['actor_loss'] for r in result.rounds[1:]]}, critic {result.value_loss!r}, "
          f"weights {digest}, {result.env_steps:,} env steps, workers {workers}, wall {wall:.1f} s, cpu {cpu:.1f} s (this process)")


if __name__ == "__main__":  # the worker processes import this file: run only as a script
    main()
