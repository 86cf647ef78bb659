# Failure class: the start faces a wall 0.3 m away (family `wall-ahead`).
# The robot's centre is 0.3 m from a 1.2 m wall straight ahead, its body 0.16 m from it;
# the goal lies 1.8 m beyond it. The first frame is obstacle in every near cell and the view's
# near edge is only 0.1 m ahead, so the first step decides: turn on the spot, never step
# forward, and find the wall's end (0.5 m to the right, 0.7 m to the left) without seeing
# it. Obstacles: the wall.
name: wall-ahead
arena: {size: [4.4, 3.2]}
start: {x: -1.5, y: 0.0, yaw: 0}
goal: {x: 0.8, y: 0.2, radius: 0.2}
obstacles:
  - {shape: box, center: [-1.1, 0.1], size: [0.2, 1.2, 0.4], yaw: 0}
