# Failure class: the goal behind the start (family `goal-behind`).
# The robot faces +x; the goal lies 2.0 m away, 169 degrees off its heading, with two
# obstacles in the room. The first view shows nothing of the way: a planner must turn
# round on odometry alone, without stepping into what it cannot see, and not mistake the
# turn for being stuck.
name: goal-behind
arena: {size: [4.6, 3.2]}
start: {x: 1.0, y: 0.2, yaw: 0}
goal: {x: -1.0, y: -0.2, radius: 0.2}
obstacles:
  - {shape: cylinder, center: [0.0, 0.6], radius: 0.15, height: 0.4}
  - {shape: box, center: [-0.2, -0.8], size: [0.5, 0.3, 0.4], yaw: 30}
