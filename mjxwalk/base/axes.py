"""What a sweep may vary, by name: the controller's parameters and the model's, with their allowed
ranges, and the shipped models commands take by name (--model). spec.py checks configs against
these; it re-exports them."""

import math

# Controller parameters a sweep may vary (cpg.CPGParams leaves and controller.GAIN_AXES), with
# their allowed ranges.
PARAMS = {
  "K0": (0.0, 10.0),
  "alpha": (-2 * math.pi, 2 * math.pi),
  "omega0": (0.5, 50.0),
  "anneal": (0.0, 1.0),
  "kappa": (0.0, 1000.0),
  "kappa_ref": (0.0, 1000.0),
  "prc_gain": (-2.0, 2.0),  # the designed phase-resetting curve (cpg.reset_curve): 0 the paper's reset, 1 none
  **{f"prc_c{k}": (-math.pi, math.pi) for k in range(8)},  # its knots (cpg.PRC_KNOTS)
  "hip_kp": (0.0, 500.0),  # the PD gains, joint side (controller.default_gains), both legs alike
  "knee_kp": (0.0, 500.0),
  "hip_kd": (0.0, 20.0),
  "knee_kd": (0.0, 20.0),
}
# Physical parameters of the model a sweep may vary ([model]; variants.py builds each variant),
# with their allowed ranges: m, kg m^2, N m s/rad, s, N m (variants.py names each one's meaning).
MODEL = {
  "torso_com_z": (-0.2, 0.4),
  "torso_iyy": (0.002, 0.1),
  "push_z": (-0.3, 0.5),
  "sole_radius": (0.01, 0.1),
  "hip_armature": (0.0, 0.05),
  "knee_armature": (0.0, 0.05),
  "joint_damping": (0.0, 0.5),
  "contact_timeconst": (0.002, 0.1),
  "contact_dampratio": (0.1, 5.0),
  "contact_dmin": (0.1, 0.9999),
  "contact_dmax": (0.1, 0.9999),
  "friction": (0.05, 3.0),
  "hip_torque": (0.2, 4.0),  # at most the controller's clamp (controller.default_gains)
  "knee_torque": (0.2, 4.0),
}
# The robots commands take by name (--model), their MJCFs in mjxwalk/assets: the fitted one, calibrated
# to the paper's Fig. 3 with the controller values the paper leaves open (K0, kappa_ref, the knee's
# stiffness) carried as numerics, is the default; the nominal one is the model as first built, the
# record of where calibration started (docs/calibration.md).
MODELS = {"fitted": "biped_fitted.xml", "nominal": "biped.xml"}
DEFAULT_ROBOT = "fitted"
DEFAULT_MODEL = MODELS[DEFAULT_ROBOT]  # the MJCF every command and config runs unless told otherwise
# A calibration stage's robot, shipped only as the start of the fitted robot's search (a config's
# [model] file may name it; no command offers it by name).
STAGE_MODELS = ("biped_calibrated.xml",)


def robot_file(model: str) -> str:
  """The MJCF a --model names: a shipped robot's file (MODELS), else model itself, the path of an
  MJCF of one's own (`mjxwalk model` writes one; biped.model_path)."""
  return MODELS.get(model, model)
