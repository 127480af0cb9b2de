"""Hardware adapter: the same jitted `controller_step` tick by tick against a robot.

`loop.run` paces ticks (default 1 kHz), reads a `Robot`'s sensors, calls the controller jitted for
the CPU, and writes torques, with torque clamps, joint-limit and fall stops and a watchdog.
Backends: `MujocoRobot` (MuJoCo C in process) and `UdpRobot` (a robot process over UDP, see
`protocol`; `mjxwalk robot-sim` is one, simulated with MuJoCo C).
"""
