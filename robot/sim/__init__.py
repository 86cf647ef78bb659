"""The simulation: the PyBullet world, the walk, the episode runner and its reports.

It sits above core, vision and planners, and nothing below imports it. The pure modules
(``camera``, ``walk``, ``options``, ``generate``, ``scoring``) import numpy and yaml only;
``robot.sim.world`` is the one module that imports pybullet (when the first World is built),
so import it by name (``from robot.sim.world import World``) where a simulator is wanted.
"""
