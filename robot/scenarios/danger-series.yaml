# Failure class: two danger-only passages in series (family `danger-series`).
# Two walls from side to side, 1.3 m apart; each has one 0.6 m gap paved with a danger mat
# (0.5 m and 0.4 m deep), the second gap 0.4 m to the left of the first, with free ground
# between the mats. Danger is the only way on, twice: whatever lets the robot accept
# danger (patience, a relaxed reward) must not be withdrawn while it is still on the first
# mat, and must come back for the second.
# Obstacles in order: the first wall below and above its gap, then the second's; danger
# in order: the first mat, then the second.
name: danger-series
arena: {size: [5.0, 3.0]}
start: {x: -2.0, y: 0.0, yaw: 0}
goal: {x: 2.0, y: 0.2, radius: 0.2}
obstacles:
  - {shape: box, center: [-0.7, -0.9], size: [0.2, 1.2, 0.4], yaw: 0}
  - {shape: box, center: [-0.7, 0.9], size: [0.2, 1.2, 0.4], yaw: 0}
  - {shape: box, center: [0.6, -0.7], size: [0.2, 1.6, 0.4], yaw: 0}
  - {shape: box, center: [0.6, 1.1], size: [0.2, 0.8, 0.4], yaw: 0}
danger:
  - {shape: box, center: [-0.7, 0.0], size: [0.5, 0.62], yaw: 0}
  - {shape: box, center: [0.6, 0.4], size: [0.4, 0.62], yaw: 0}
