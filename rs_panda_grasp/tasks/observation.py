"""The paper's 46-dim state of a grasp task, and the robosuite observables that expose it.

A mixin of :class:`~rs_panda_grasp.tasks.base.PandaGraspEnv`: ``_setup_state_views`` (called from the
task's ``_setup_references``) takes views of MuJoCo's buffers once, ``state_vector`` reads the state
through them, and robosuite's observables read slices of that one computation.
"""

from __future__ import annotations

from collections import OrderedDict

import mujoco
import numpy as np
from robosuite.utils.observables import NO_DELAY, Observable, sensor

from rs_panda_grasp.tasks import compiled
from rs_panda_grasp.tasks import state as S
from rs_panda_grasp.tasks.state import PROPRIO_KEYS, STATE_DIM, STATE_LAYOUT

_SITE = mujoco.mjtObj.mjOBJ_SITE


def _live_view(array: np.ndarray, selection: slice | np.ndarray, what: str) -> np.ndarray:
    """``array[selection]`` as a view (it follows MuJoCo's writes); only a slice gives one."""
    if not isinstance(selection, slice):
        raise ValueError(f"{what}: the robot's indices are not consecutive, so no live view of MuJoCo's buffer exists")
    return array[selection]


class StateObservation:
    """The state vector and its observables (robosuite's ``_setup_observables`` and ``_update_observables`` hooks)."""

    def _setup_state_views(self) -> None:
        """Views of the MuJoCo rows the state reads, and its buffers (after the ids are cached)."""
        # They stay current as MuJoCo writes, and are rebuilt at every reset (robosuite calls
        # _setup_references then): the per-step reads skip pybind's attribute lookups.
        d = self._mj_data
        self._arm_qpos_view = _live_view(d.qpos, self._arm_qpos_sel, "arm qpos")
        self._arm_qvel_view = _live_view(d.qvel, self._arm_dof_sel, "arm qvel")
        self._arm_qacc_view = _live_view(d.qacc, self._arm_dof_sel, "arm qacc")
        self._finger_qpos_view = _live_view(d.qpos, self._finger_qpos_sel, "finger qpos")
        self._grip_xpos_view = d.site_xpos[self._grip_site]
        self._grip_xmat_view = d.site_xmat[self._grip_site]
        self._object_xpos_view = d.xpos[self._object_body]
        self._object_xquat_view = d.xquat[self._object_body]
        self._warning_numbers = d.warning.number
        self._qacc_view = d.qacc
        self._ctrl_view = d.ctrl  # the lean step writes the finger targets through it
        self._contact_code_list = self._contact_code.tolist()  # finger_contacts reads Python ints
        self._obstacle_list = self._is_obstacle.tolist()  # and obstacle_collision Python bools
        self._robot_list = self._is_robot.tolist()
        self._robot_or_object_list = (self._is_robot | self._is_object).tolist()
        self._state = np.zeros(STATE_DIM)
        #: Set by the lean ``step`` when its reward has just computed the state from this very data.
        self._state_is_current = False
        self._vel6 = np.zeros(6)
        self._quat_wxyz = np.zeros(4)

    def _setup_observables(self) -> "OrderedDict[str, Observable]":
        """Only our 46-dim state (plus robosuite's camera observables, if enabled).

        Modalities ``robot0_proprio`` (36) and ``object`` (10) make robosuite's GymWrapper
        concatenate exactly the paper's vector.
        """
        observables: OrderedDict[str, Observable] = OrderedDict()
        for key in STATE_LAYOUT:
            modality = "robot0_proprio" if key in PROPRIO_KEYS else "object"
            name = f"robot0_{key}" if key in PROPRIO_KEYS else key
            observables[name] = Observable(
                name=name, sensor=self._state_sensor(key, modality), sampling_rate=self.control_freq
            )
        if self.use_camera_obs:
            for name, obs in super()._setup_observables().items():
                if obs.modality == "image":
                    observables[name] = obs
        return observables

    def _state_sensor(self, key: str, modality: str):
        part = STATE_LAYOUT[key]

        @sensor(modality=modality)
        def state_part(obs_cache):
            return self._state[part].copy()  # computed once per update by _update_observables

        state_part.__name__ = key
        return state_part

    def _update_observables(self, force: bool = False) -> None:
        """Compute the 46-dim state once, then let robosuite's observables read their slices of it.

        Each of the state's 11 observables used to call ``state_vector`` itself: 11 evaluations per
        ``env.step``, most of the observation-dict path's cost. Computed here, right before robosuite
        samples its observables, the state is as current as before.
        """
        if hasattr(self, "_state") and not self._state_is_current:
            self.state_vector()
        self._state_is_current = False  # good for this one update only
        super()._update_observables(force=force)

    def _observations_after_step(self, substeps_ran: bool) -> "OrderedDict[str, np.ndarray]":
        """robosuite's observation dict after a policy step, each observable at its own sampling rate and delay.

        An observable at the control rate without delay is sampled at the step's final state (robosuite samples
        it at the first substep, before the last kinematics: a substep stale). Any other keeps robosuite's
        timing: its timer advances by the step (here, on the lean path, whose compiled substeps ran no
        observables; robosuite's loop did otherwise), so a rate of control_freq / 5 gives a new value every
        5th step, as in any robosuite env.
        """
        if not self._state_is_current:
            self.state_vector()
        cache = self._obs_cache
        for observable in self._observables.values():
            if not observable.is_enabled():
                continue
            if observable._delayer is NO_DELAY and abs(observable._sampling_timestep - self.control_timestep) < 1e-12:
                observable.update(timestep=0.0, obs_cache=cache, force=True)
            elif not substeps_ran:
                for _ in range(self.n_substeps):
                    observable.update(timestep=self.model_timestep, obs_cache=cache)
        self._state_is_current = False
        return self._get_observations()

    # ----------------------------------------------------------------- state
    def state_vector(self) -> np.ndarray:
        """The paper's 46-dim state from the current MuJoCo data (see ``STATE_LAYOUT``).

        sin, cos and MuJoCo's own conversions run here; the copies into the vector, one compiled
        call (``tasks/compiled.py``: the same numbers as one numpy assignment per block).
        """
        s, quat, vel6 = self._state, self._quat_wxyz, self._vel6
        q = self._arm_qpos_view
        np.sin(q, out=s[S.SIN])
        np.cos(q, out=s[S.COS])
        mujoco.mju_mat2Quat(quat, self._grip_xmat_view)
        mujoco.mj_objectVelocity(self._mj_model, self._mj_data, _SITE, self._grip_site, vel6, 0)
        compiled.assemble_state(s, self._arm_qvel_view, self._finger_qpos_view, self._grip_xpos_view, quat, vel6,
                                self._object_xpos_view, self._object_xquat_view)
        if not self.observe_object_orientation:
            S.hide_object_orientation(s)
        return s
