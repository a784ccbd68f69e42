"""The grasp's dynamics that a real cell changes: which bodies are the objects, which geoms grip, their
friction and the objects' mass.

A real Panda's pads and a real cell's objects do not have the model's friction, nor its objects' mass. The
stress test scales each once for a whole evaluation (``perturbations.grasp_friction_scale``,
``object_mass_scale``); the task options ``grasp_friction_range`` and ``object_mass_range`` draw a factor per
episode, so that a policy can be trained for the range. Both act on the same model fields through
:class:`GraspFriction` and :class:`ObjectMass`, and compose: the per-episode draw multiplies whatever the
perturbation has made the nominal.
"""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np


def object_bodies(task: Any) -> np.ndarray:
    """Ids of every body of the scene's graspable objects (all four candidates in the any-object scenes)."""
    m = task._mj_model
    objects = list(getattr(task, "candidates", {}).values()) or [task.object]
    roots = [task.sim.model.body_name2id(obj.root_body) for obj in objects]
    return np.flatnonzero(np.isin(m.body_rootid, roots) & (np.arange(m.nbody) > 0))


def finger_geoms(task: Any) -> np.ndarray:
    """Mask of the gripper's finger geoms, pads included (whatever ``contact_geoms`` counts as touching)."""
    geoms = task.robots[0].gripper["right"].important_geoms
    names = [*geoms["left_finger"], *geoms["right_finger"], *geoms["left_fingerpad"], *geoms["right_fingerpad"]]
    return task._geom_mask(names)


def grasp_geoms(task: Any) -> np.ndarray:
    """Mask of every geom of a finger-object contact: the objects' and the fingers'.

    MuJoCo gives a contact the larger sliding friction of its two geoms, so both sides must scale
    together (the pads' 2.0 would otherwise mask an object made more slippery).
    """
    return np.isin(task._mj_model.geom_bodyid, object_bodies(task)) | finger_geoms(task)


class GraspFriction:
    """The sliding friction of the grasp's geoms in one MuJoCo model, as a factor on their nominal values."""

    def __init__(self, model: Any, mask: np.ndarray) -> None:
        self.model = model
        self.mask = mask
        self.nominal = model.geom_friction[mask, 0].copy()
        #: The factor in force now (1: the nominal friction).
        self.scale = 1.0

    def set_scale(self, scale: float) -> None:
        """Make the grasp's friction ``scale`` times the nominal (sliding friction needs no ``mj_setConst``)."""
        self.scale = float(scale)
        self.model.geom_friction[self.mask, 0] = self.nominal * self.scale

    def scale_nominal(self, factor: float) -> None:
        """Multiply the nominal friction itself by ``factor`` (an evaluation's perturbation), keeping the scale."""
        self.nominal = self.nominal * float(factor)
        self.set_scale(self.scale)


class ObjectMass:
    """The mass and rotational inertia of the scene's object bodies in one MuJoCo model, as a factor on the nominal.

    Scaling both by one factor keeps each body's density and shape (its inertia ellipsoid). MuJoCo derives
    constants from them (subtree masses, the constraint solver's inverse weights at ``qpos0``), so every
    change reruns ``mj_setConst``, on a scratch ``MjData`` of its own: the live state is left untouched.
    """

    def __init__(self, model: Any, bodies: np.ndarray) -> None:
        self.model = model
        self.bodies = bodies
        self.nominal_mass = model.body_mass[bodies].copy()
        self.nominal_inertia = model.body_inertia[bodies].copy()
        self._scratch = mujoco.MjData(model)
        #: The factor in force now (1: the nominal mass).
        self.scale = 1.0

    def set_scale(self, scale: float) -> None:
        """Make the objects ``scale`` times their nominal mass and inertia."""
        self.scale = float(scale)
        self.model.body_mass[self.bodies] = self.nominal_mass * self.scale
        self.model.body_inertia[self.bodies] = self.nominal_inertia * self.scale
        mujoco.mj_setConst(self.model, self._scratch)

    def scale_nominal(self, factor: float) -> None:
        """Multiply the nominal mass and inertia by ``factor`` (an evaluation's perturbation), keeping the scale."""
        self.nominal_mass = self.nominal_mass * float(factor)
        self.nominal_inertia = self.nominal_inertia * float(factor)
        self.set_scale(self.scale)
