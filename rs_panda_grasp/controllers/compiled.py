"""The joint-velocity law's per-policy-step arithmetic, compiled (numba), for the lean step path.

On 7-element arrays numpy spends its time in per-call overhead: the interval's reference and the
substep's torques were ~30 numpy calls an env step, ~20% of the gym step on a 2-core EPYC. These
kernels do the same operations in the same order on the same buffers, so their results are the
numpy path's bit for bit (``tests/test_controller.py`` checks it on random states; the recorded
trajectories check the whole step):

* ``interval_goal``: ``JointVelocityLaw.set_goal`` plus the interval's references (row k:
  ``ref_prev + (k + 1) / n (goal - ref_prev)``) divided by the friction smoothing; the caller takes
  ``np.tanh`` of that in place (numpy's tanh, whose last bit may differ from libm's);
* ``arm_torques``: ``M k_v (ref - qdot) + qfrc_bias - qfrc_passive + tanh(.) frictionloss``, clipped,
  written into ``ctrl``. ``M v`` walks MuJoCo's sparse ``qM`` as ``mj_mulM`` does (each dof's row:
  the diagonal at ``dof_Madr``, then its ancestors), in ``mj_mulM``'s order of additions.

numba is robosuite's own dependency; ``cache=True`` compiles once per installation, not per process.
"""

from __future__ import annotations

from numba import njit


@njit(cache=True, nogil=True)
def interval_goal(arm_action, max_velocity, reference, ref_prev, ref_goal, step, fractions, smoothing, refs, ff_arg):  # pragma: no cover - compiled
    """``set_goal`` and the interval's references; ``ff_arg`` gets ``refs / smoothing`` (tanh's argument)."""
    n = arm_action.shape[0]
    for j in range(n):
        ref_prev[j] = reference[j]
        g = min(arm_action[j], 1.0)
        g = max(g, -1.0)
        g = g * max_velocity[j]
        ref_goal[j] = g
        step[j] = g - ref_prev[j]
    for k in range(fractions.shape[0]):
        f = fractions[k]
        for j in range(n):
            r = f * step[j]
            r = r + ref_prev[j]
            refs[k, j] = r
            ff_arg[k, j] = r / smoothing


@njit(cache=True, nogil=True)
def arm_torques(qM, madr, parent, simple, dof, act, kv, ref, tanh_ff, frictionloss, qvel, bias, passive, low, high, vec, mv, ctrl, torques):  # pragma: no cover - compiled
    """One substep's arm torques from the current ``qM``, ``qvel``, ``qfrc_bias``, ``qfrc_passive``, into ``ctrl[act]``."""
    n = dof.shape[0]
    nv = vec.shape[0]
    for k in range(n):
        err = ref[k] - qvel[dof[k]]
        vec[dof[k]] = kv[k] * err
    for i in range(nv):  # mj_mulM: mv = M vec
        adr = madr[i]
        mv[i] = qM[adr] * vec[i]
        if simple[i]:
            continue
        j = parent[i]
        while j >= 0:
            adr += 1
            mv[i] += qM[adr] * vec[j]
            mv[j] += qM[adr] * vec[i]
            j = parent[j]
    for k in range(n):
        d = dof[k]
        tau = mv[d] + bias[d]
        tau = tau - passive[d]
        tau = tau + tanh_ff[k] * frictionloss[k]
        if tau < low[k]:
            tau = low[k]
        if tau > high[k]:
            tau = high[k]
        torques[k] = tau
        ctrl[act[k]] = tau

