"""The pure core: the biped's model and index, the CPG, the DMPs, the controller and its 1 kHz tick,
the physics and the MJX rollout. Jittable, no I/O.
"""
