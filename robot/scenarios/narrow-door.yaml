# Failure class: a door about 1.2 robot widths wide that the body can pass (family
# `narrow-door`).
# A wall from side to side; its one door is 0.34 m wide, 1.21 times the NAO's 0.28 m, so
# the body clears each jamb by 3 cm. In the 5x5 view the door is narrower than two cells
# and every cell around it is part obstacle: a planner that keeps a margin, or that steps
# to cell centres, refuses a door the body fits through. The door lies on the straight
# line from the start to the goal: one off the line asks for a turn inside the doorway,
# which even the oracle's follower does not make without touching a jamb.
# Obstacles in order: the wall below the door, then above it.
name: narrow-door
arena: {size: [4.0, 3.0]}
start: {x: -1.5, y: 0.0, yaw: 0}
goal: {x: 1.4, y: 0.2, radius: 0.2}
obstacles:
  - {shape: box, center: [0.1, -0.78], size: [0.15, 1.44, 0.4], yaw: 0}
  - {shape: box, center: [0.1, 0.89], size: [0.15, 1.22, 0.4], yaw: 0}
