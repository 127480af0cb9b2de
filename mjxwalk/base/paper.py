"""The paper's numbers that mjxwalk's results are set beside (Nakanishi et al., Secs. III-V)."""

TOLERANCE = {  # Sec. IV: mean over phases of the largest tolerated force, N (backward < 0)
  "reset": {"forward": 4.83, "backward": -1.58},
  "no_reset": {"forward": 1.79, "backward": -0.88},
}
PUSH_DURATION_S = 0.1  # Fig. 3's push duration
# Sec. IV's extremes of Fig. 3 with reset, (phase rad, force N); the backward minimum at 0.4 and 0.5 rad
FIG3_EXTREMES = ((1.1, 9.1), (2.7, 2.2), (4.9, -2.4), (0.4, -1.0), (0.5, -1.0))
NO_RESET_AT_1_1 = 3.9  # N: the forward push tolerated without reset at 1.1 rad (Sec. IV)
EXTREMES = (
  "forward max 9.1 N at 1.1 rad, min 2.2 N at 2.7 rad; backward max -2.4 N at 4.9 rad, min -1.0 N at 0.4-0.5 rad"
)
GAIT = dict(period_s=0.37, speed_mps=0.51)  # Sec. V, the robot's steady step period and speed
CHOICE = dict(K0=0.05, alpha=0.8, anneal=1.0, omega0=5.71)  # Sec. V, the robot experiment's controller settings
