"""What a real Panda would be sent, tick by tick, against Franka's published limits (deploy_check's instruments).

:class:`CommandMonitor` watches the joint-velocity interface's stream (velocity, acceleration, jerk),
:class:`TorqueMonitor` the same law as the torque interface would take it, :class:`PositionMonitor`
the joint angles against the position limits, and :class:`RateLimiter` bounds a stream the way
libfranka's ``limitRate`` does. Each is plain numpy with no simulator in it, so a test can feed it
known signals.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from rs_panda_grasp.franka import (
    FRANKA_CONTROL_PERIOD,
    FRANKA_JOINT_LOWER,
    FRANKA_JOINT_UPPER,
    FRANKA_MAX_JOINT_ACCELERATION,
    FRANKA_MAX_JOINT_JERK,
    FRANKA_MAX_JOINT_TORQUE,
    FRANKA_MAX_JOINT_VELOCITY,
    FRANKA_MAX_TORQUE_RATE,
)

#: Relative slack on a limit: a limiter that sits exactly on one is not violating it.
LIMIT_TOLERANCE = 1e-9


@dataclass
class Limits:
    """Per-joint command limits (default: the Panda's, from libfranka)."""

    velocity: np.ndarray = field(default_factory=FRANKA_MAX_JOINT_VELOCITY.copy)
    acceleration: np.ndarray = field(default_factory=FRANKA_MAX_JOINT_ACCELERATION.copy)
    jerk: np.ndarray = field(default_factory=FRANKA_MAX_JOINT_JERK.copy)


class CommandMonitor:
    """Records a stream of 1 kHz velocity commands: per-joint maxima of |v|, |a|, |j| and violating ticks.

    The stream starts from rest (v = a = 0 before the first command), as a robot at standstill.
    """

    def __init__(self, dt: float = FRANKA_CONTROL_PERIOD, limits: Limits | None = None, n: int = 7) -> None:
        self.dt = dt
        self.limits = limits or Limits()
        self.max_velocity = np.zeros(n)
        self.max_acceleration = np.zeros(n)
        self.max_jerk = np.zeros(n)
        self.ticks = 0
        self.violating_ticks = 0
        self.reset()

    def reset(self) -> None:
        """A new episode: the robot at rest."""
        self._v = np.zeros_like(self.max_velocity)
        self._a = np.zeros_like(self.max_velocity)

    def __call__(self, v: np.ndarray) -> np.ndarray:
        a = (v - self._v) / self.dt
        j = (a - self._a) / self.dt
        np.maximum(self.max_velocity, np.abs(v), out=self.max_velocity)
        np.maximum(self.max_acceleration, np.abs(a), out=self.max_acceleration)
        np.maximum(self.max_jerk, np.abs(j), out=self.max_jerk)
        lim, slack = self.limits, 1 + LIMIT_TOLERANCE
        over = (np.abs(v) > lim.velocity * slack) | (np.abs(a) > lim.acceleration * slack) | (np.abs(j) > lim.jerk * slack)
        self.ticks += 1
        self.violating_ticks += int(over.any())
        self._v, self._a = v.copy(), a
        return v

    def continue_from(self, other: CommandMonitor) -> None:
        """Go on from ``other``'s last command (one stream watched in two parts: the episode, then its stop)."""
        self._v, self._a = other._v.copy(), other._a.copy()

    def report(self) -> dict[str, Any]:
        lim = self.limits
        return {
            "ticks": self.ticks,
            "violating_ticks": self.violating_ticks,
            "violating_share": self.violating_ticks / max(self.ticks, 1),
            "max_velocity": self.max_velocity.tolist(),
            "max_acceleration": self.max_acceleration.tolist(),
            "max_jerk": self.max_jerk.tolist(),
            "velocity_limit": lim.velocity.tolist(),
            "acceleration_limit": lim.acceleration.tolist(),
            "jerk_limit": lim.jerk.tolist(),
            "velocity_ok": bool(np.all(self.max_velocity <= lim.velocity * (1 + LIMIT_TOLERANCE))),
            "acceleration_ok": bool(np.all(self.max_acceleration <= lim.acceleration * (1 + LIMIT_TOLERANCE))),
            "jerk_ok": bool(np.all(self.max_jerk <= lim.jerk * (1 + LIMIT_TOLERANCE))),
        }


class TorqueMonitor:
    """What the paper's law would send on libfranka's torque interface, tick by tick: its maxima and violations.

    libfranka's ``Torques`` exclude gravity and friction (the robot adds them), so the command is the
    law's ``M(q) kv (qdot_ref - qdot) + c(q, qdot)``, computed here from the simulated state (this
    model's M, armature included). It starts from rest (0 before the first tick), as the robot does.
    """

    def __init__(self, dt: float = FRANKA_CONTROL_PERIOD, n: int = 7) -> None:
        self.dt = dt
        self.max_torque = np.zeros(n)
        self.max_rate = np.zeros(n)
        self.ticks = 0
        self.violating_ticks = 0
        self.reset()

    def reset(self) -> None:
        self._tau = np.zeros_like(self.max_torque)

    def continue_from(self, other: TorqueMonitor) -> None:
        """Go on from ``other``'s last command (the episode's stream, then its stop)."""
        self._tau = other._tau.copy()

    def __call__(self, tau: np.ndarray) -> None:
        rate = np.abs(tau - self._tau) / self.dt
        np.maximum(self.max_torque, np.abs(tau), out=self.max_torque)
        np.maximum(self.max_rate, rate, out=self.max_rate)
        over = (np.abs(tau) > FRANKA_MAX_JOINT_TORQUE) | (rate > FRANKA_MAX_TORQUE_RATE)
        self.ticks += 1
        self.violating_ticks += int(over.any())
        self._tau = tau.copy()

    def report(self) -> dict[str, Any]:
        return {
            "ticks": self.ticks,
            "violating_ticks": self.violating_ticks,
            "violating_share": self.violating_ticks / max(self.ticks, 1),
            "max_torque": self.max_torque.tolist(),
            "max_torque_rate": self.max_rate.tolist(),
            "torque_limit": FRANKA_MAX_JOINT_TORQUE.tolist(),
            "torque_rate_limit": FRANKA_MAX_TORQUE_RATE,
            "within_limits": bool(np.all(self.max_torque <= FRANKA_MAX_JOINT_TORQUE)
                                  and np.all(self.max_rate <= FRANKA_MAX_TORQUE_RATE)),
        }


class PositionMonitor:
    """The joint angles tick by tick against Franka's position limits: the closest approach and the ticks past one.

    Past a limit the real robot's reflex stops it (``joint_position_limits_violation``), so one such
    tick ends an episode there, whatever the simulated joint's soft limit allowed.
    """

    def __init__(self, lower: np.ndarray = FRANKA_JOINT_LOWER, upper: np.ndarray = FRANKA_JOINT_UPPER) -> None:
        self.lower, self.upper = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
        self.min_position = np.full(self.lower.shape, np.inf)
        self.max_position = np.full(self.lower.shape, -np.inf)
        self.ticks = 0
        self.violating_ticks = 0

    def __call__(self, q: np.ndarray) -> None:
        np.minimum(self.min_position, q, out=self.min_position)
        np.maximum(self.max_position, q, out=self.max_position)
        self.ticks += 1
        self.violating_ticks += int(np.any(q < self.lower) or np.any(q > self.upper))

    def report(self) -> dict[str, Any]:
        seen = self.ticks > 0
        margin = np.minimum(self.min_position - self.lower, self.upper - self.max_position) if seen else np.full(self.lower.shape, np.nan)
        return {
            "ticks": self.ticks,
            "violating_ticks": self.violating_ticks,
            "min_position": self.min_position.tolist() if seen else None,
            "max_position": self.max_position.tolist() if seen else None,
            "lower_limit": self.lower.tolist(),
            "upper_limit": self.upper.tolist(),
            "min_margin": margin.tolist(),  # rad to the nearer limit at the closest approach; negative: past it
            "within_limits": self.violating_ticks == 0,
        }


def franka_torque(model: Any, data: Any, law: Any, qdot_ref: np.ndarray, scratch: np.ndarray) -> np.ndarray:
    """``M(q) kv (qdot_ref - qdot) + c(q, qdot)`` on the arm's joints: the law without gravity and friction."""
    import mujoco

    scratch[:] = 0.0
    scratch[law.dof] = law.kv * (qdot_ref - data.qvel[law.dof])
    inertial = np.zeros(model.nv)
    mujoco.mj_mulM(model, data, inertial, scratch)
    gravity = model.opt.gravity.copy()
    model.opt.gravity[:] = 0.0  # mj_rne without gravity and without qacc: the Coriolis and centrifugal forces alone
    try:
        coriolis = np.zeros(model.nv)
        mujoco.mj_rne(model, data, 0, coriolis)
    finally:
        model.opt.gravity[:] = gravity
    return (inertial + coriolis)[law.dof]


class RateLimiter:
    """Clip a 1 kHz velocity command so that jerk, acceleration and velocity stay within the limits.

    Like libfranka's ``limitRate`` for joint velocities: from the last command's velocity and
    acceleration, the acceleration the new command asks for is clipped to the acceleration limit
    and to what still lets the jerk limit brake before the velocity limit (libfranka brakes
    ahead too), then to the jerk limit, then the velocity to its limit.
    """

    def __init__(self, dt: float = FRANKA_CONTROL_PERIOD, limits: Limits | None = None, n: int = 7) -> None:
        self.dt = dt
        self.limits = limits or Limits()
        self._v = np.zeros(n)
        self._a = np.zeros(n)

    def reset(self) -> None:
        self._v[:] = 0.0
        self._a[:] = 0.0

    def _braking_bound(self, room: np.ndarray) -> np.ndarray:
        j, dt = self.limits.jerk, self.dt
        return j * (-1.5 * dt + np.sqrt(2.25 * dt * dt + 2.0 * room / j))

    def __call__(self, v_desired: np.ndarray) -> np.ndarray:
        lim, dt = self.limits, self.dt
        a_desired = (v_desired - self._v) / dt
        # the acceleration may not exceed what still lets the jerk limit bring it to zero before the
        # velocity limit, as libfranka's limitRate brakes ahead: ramping a down by j dt per tick
        # covers a dt (1 + 2 + ... ) ~ a^2 / (2 j) + 1.5 a dt of velocity, which must fit the room left
        room_up = np.maximum(lim.velocity - self._v, 0.0)
        room_down = np.maximum(lim.velocity + self._v, 0.0)
        hi = np.minimum(lim.acceleration, self._braking_bound(room_up))
        lo = np.maximum(-lim.acceleration, -self._braking_bound(room_down))
        a = np.clip(a_desired, lo, hi)
        a = np.clip(a, self._a - lim.jerk * dt, self._a + lim.jerk * dt)  # jerk has the last word
        v = np.clip(self._v + a * dt, -lim.velocity, lim.velocity)
        self._a = (v - self._v) / dt
        self._v = v
        return v.copy()
