#!/bin/bash
# After the obstacle stages: ship the new stages into /work/main/runs, evaluate held out, regenerate the report.
set -u
while [ $(grep -l "done in" /tmp/w3_obs_s0.log /tmp/w3_obs_s1.log 2>/dev/null | wc -l) -lt 2 ]; do sleep 15; done
M=/work/main/runs/recommended
B=/tmp/b_runs/recommended
mkdir -p /tmp/old_runs/seed_1
for st in smoothing obstacles; do
  mv $M/$st /tmp/old_runs/$st; cp -r $B/$st $M/$st
  mv $M/seed_1/$st /tmp/old_runs/seed_1/$st; cp -r $B/seed_1/$st $M/seed_1/$st
done
echo shipped-copied
cd /work/main
R='--env-option object_xy_range=[0.08,0.08] --env-option joint_noise=0.02'
O=docs/results/recommended/chain_weight3
ev() { name=$1; shift; /usr/bin/time -f "$name wall %e s" .venv/bin/python -m rs_panda_grasp.evaluate "$@" --seed 424242 --workers 1 --json $O/$name.json > $O/$name.txt 2>&1; tail -n 1 $O/$name.txt; }
obst() {
  s=$1; d=$2
  ev s${s}_obstacles_obstacle_scene $d/obstacles --env PandaGraspObstacles --env-option "object_xy_range=[0.0,0.0]" --env-option joint_noise=0.02 --episodes 200
  ev s${s}_obstacles_any_R $d/obstacles --env PandaGraspAnyObject $R --episodes 200
  ev s${s}_obstacles_any_R_with_obstacles $d/obstacles --env PandaGraspAnyObjectObstacles $R --episodes 200
}
( obst 1 runs/recommended/seed_1; ev s1_smoothing_any_R_1000 runs/recommended/seed_1/smoothing --env PandaGraspAnyObject $R --episodes 1000 ) > $O/chain1.log 2>&1 &
( obst 0 runs/recommended; /usr/bin/time -f "report wall %e s" .venv/bin/python -m rs_panda_grasp.report runs/recommended --episodes 100 --workers 2 > $O/report.log 2>&1; echo REPORTDONE; ev s0_smoothing_any_R_1000 runs/recommended/smoothing --env PandaGraspAnyObject $R --episodes 1000 ) > $O/chain0.log 2>&1 &
wait
echo ALLDONE
