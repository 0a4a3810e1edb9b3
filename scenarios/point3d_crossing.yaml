# A point robot (1 m/s, 2 m/s^2) crosses a wall through a 0.5 m opening while spheres cross its way at 0.5 to
# 0.8 m/s: back and forth in front of and behind the wall (each on a collision course with the straight way
# through the opening), round a loop on the goal side, and a larger one across
# the room. Perception gives the obstacles' velocities (velocities: given).
name: point3d_crossing
seed: 1
episodes: 50
robot: {point: {dimension: 3, radius: 0.05, lower: [0, 0, 0], upper: [2, 2, 2], max_velocity: 1.0, max_acceleration: 2.0}}
start: [0.2, 0.3, 0.4]
goal: [1.8, 1.7, 1.6]
static_obstacles:             # the wall at x = 1 with an opening y, z in [0.75, 1.25]
  - {id: wall_bottom, shape: box, size: [0.1, 2.0, 0.75], position: [1.0, 1.0, 0.375]}
  - {id: wall_top, shape: box, size: [0.1, 2.0, 0.75], position: [1.0, 1.0, 1.625]}
  - {id: wall_left, shape: box, size: [0.1, 0.75, 0.5], position: [1.0, 0.375, 1.0]}
  - {id: wall_right, shape: box, size: [0.1, 0.75, 0.5], position: [1.0, 1.625, 1.0]}
dynamic_obstacles:
  - {id: front, motion: linear, shape: sphere, radius: 0.1, from: [0.6, 0.2, 0.7], to: [0.6, 1.8, 0.7], speed: 0.6, bounce: true}
  - {id: behind, motion: linear, shape: sphere, radius: 0.1, from: [1.4, 1.35, 0.2], to: [1.4, 1.35, 1.8], speed: 0.5, bounce: true}
  - {id: loop, motion: waypoints, shape: sphere, radius: 0.08, points: [[1.5, 0.3, 1.5], [1.7, 1.7, 1.2], [1.2, 1.5, 0.4]], speed: 0.8, loop: true}
  - {id: across, motion: linear, shape: sphere, radius: 0.15, from: [0.2, 1.7, 0.3], to: [0.8, 0.3, 1.7], speed: 0.8, bounce: true, start_time: 1.0}
manager:
  clock: simulated
  budget: work
  work_budget: 20000
  time_limit: 40
  resolution: 0.003          # 1 cm steps in this 3.5 m-wide space
  velocities: given          # or estimated (from the timestamped poses), none (seen still)
replanners: [MARS, DRRT, AnytimeDRRT, DRRTstar, MPRRT, {name: FromScratch, planner: RRTConnect}]
