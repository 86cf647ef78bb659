# Failure class: a danger gap beside a free detour about three times longer (family
# `danger-or-detour`).
# The goal stands in a walled room 1.8 m x 2.2 m. The wall facing the start has a 0.6 m
# gap paved with a 0.35 m danger mat on the straight line; the room's free door is in the
# far wall, so the free way runs round the outside of the room and back: about three times
# the 2.2 m straight through. The paper's words favour the free way; a robot that sees
# 0.6 m ahead cannot know that it exists. The oracle (a danger metre costs five free
# metres) crosses the mat, and by the needless-danger rule (a free way more than twice the
# oracle's length) crossing it is not needless.
# Obstacles in order: the near wall below and above the mat, the far wall below and above
# its door, the room's two sides. stuck_steps 300: once the robot has stood at the mat,
# the free way gains nothing on the goal for about 6 m.
name: danger-or-detour
arena: {size: [5.6, 3.8]}
start: {x: -2.2, y: 0.0, yaw: 0}
goal: {x: 0.2, y: 0.0, radius: 0.2}
obstacles:
  - {shape: box, center: [-0.3, -0.7], size: [0.15, 0.8, 0.4], yaw: 0}
  - {shape: box, center: [-0.3, 0.7], size: [0.15, 0.8, 0.4], yaw: 0}
  - {shape: box, center: [1.5, -0.6], size: [0.15, 1.0, 0.4], yaw: 0}
  - {shape: box, center: [1.5, 0.8], size: [0.15, 0.6, 0.4], yaw: 0}
  - {shape: box, center: [0.6, -1.175], size: [1.95, 0.15, 0.4], yaw: 0}
  - {shape: box, center: [0.6, 1.175], size: [1.95, 0.15, 0.4], yaw: 0}
danger:
  - {shape: box, center: [-0.3, 0.0], size: [0.35, 0.62], yaw: 0}
limits: {max_steps: 1500, stuck_steps: 300}
