"""Controllers: the paper's joint-velocity law, registered with robosuite."""

from rs_panda_grasp.controllers.joint_velocity import (
    CONFIG_PATH,
    DEFAULT_FRICTION_SMOOTHING,
    DEFAULT_MAX_JOINT_VELOCITY,
    PAPER_KV,
    FingerPositionController,
    JointVelocityLaw,
    PaperJointVelocityComposite,
    PaperJointVelocityController,
    finger_targets,
    paper_controller_config,
)

__all__ = [
    "CONFIG_PATH",
    "DEFAULT_FRICTION_SMOOTHING",
    "DEFAULT_MAX_JOINT_VELOCITY",
    "PAPER_KV",
    "FingerPositionController",
    "JointVelocityLaw",
    "PaperJointVelocityComposite",
    "PaperJointVelocityController",
    "finger_targets",
    "paper_controller_config",
]
