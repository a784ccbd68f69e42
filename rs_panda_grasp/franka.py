"""The Franka Emika Panda's published command limits, named once (deploy_check checks them, export states them).

Sources, joints 1-7: libfranka ``include/franka/rate_limiting.h`` for velocity, acceleration and jerk
(as docs/facts.md records them) and for the torque rate (``kMaxTorqueRate``, 1000 N m/s nominal);
the Panda's datasheet for the joint torques (87 N m on joints 1-4, 12 N m on 5-7).
"""

from __future__ import annotations

import numpy as np

#: Joint-velocity interface: |qdot| (rad/s), |qddot| (rad/s^2), |qdddot| (rad/s^3).
FRANKA_MAX_JOINT_VELOCITY = np.array([2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61])  # rad/s
FRANKA_MAX_JOINT_ACCELERATION = np.array([15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0])  # rad/s^2
FRANKA_MAX_JOINT_JERK = np.array([7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0])  # rad/s^3
#: libfranka's torque interface (``Torques``: without gravity and friction): |tau| per joint (N m) and |dtau/dt| (N m/s),
#: from rate_limiting.h (kMaxTorqueRate) and the Panda's datasheet.
FRANKA_MAX_JOINT_TORQUE = np.array([87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0])
FRANKA_MAX_TORQUE_RATE = 1000.0
#: libfranka's control period (``kDeltaT``), s: the robot takes a command every 1 ms.
FRANKA_CONTROL_PERIOD = 1e-3
#: Joint position limits (rad), joints 1-7, from Franka's datasheet (the robot's reflex stops it past them);
#: robosuite's Panda model has the same ranges (a test checks it).
FRANKA_JOINT_LOWER = np.array([-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973])
FRANKA_JOINT_UPPER = np.array([2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973])
