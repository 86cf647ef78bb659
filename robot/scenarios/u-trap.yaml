# Failure class: a U-shaped trap facing the robot, a local minimum (family `u-trap`).
# Heading straight for the goal the robot walks into a pocket 1.0 m wide and 0.8 m deep
# whose back wall lies across the straight line; every step that leaves the pocket first
# takes it away from the goal. The robot sees 0.1-0.67 m ahead, so it meets the back wall
# only once inside. A planner that scores cells by the goal's direction alone turns back
# into the pocket; the oracle walks round the outside of an arm.
# Obstacles in order: the back wall, then the two arms. stuck_steps 150: backing out of the
# pocket gains nothing on the goal for a while. Variants: robot-nav generate --family u-trap.
name: u-trap
arena: {size: [5.0, 3.4]}
start: {x: -2.0, y: 0.0, yaw: 0}
goal: {x: 1.8, y: 0.1, radius: 0.2}
obstacles:
  - {shape: box, center: [0.375, 0.0], size: [0.15, 1.3, 0.4], yaw: 0}
  - {shape: box, center: [-0.1, -0.575], size: [0.8, 0.15, 0.4], yaw: 0}
  - {shape: box, center: [-0.1, 0.575], size: [0.8, 0.15, 0.4], yaw: 0}
limits: {max_steps: 800, stuck_steps: 150}
