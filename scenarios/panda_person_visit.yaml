# A Panda moves between two poses while a person (a capsule of body size and a head, both marked human) walks up
# to it, stands beside it for 4 s and walks away. Speed and separation monitoring slows the robot, down to a stop,
# while the person is closer than the protective separation distance, and lets it go on when they leave.
name: panda_person_visit
seed: 1
episodes: 50
robot: {urdf: panda/panda.urdf, base_link: panda_link0, tip_link: panda_link8, max_acceleration: 3.0}
queries:
  - {start: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785], goal: [1.5, 0.3, 0.5, -1.5, 0.3, 2.0, 0.0]}
  - {start: [1.5, 0.3, 0.5, -1.5, 0.3, 2.0, 0.0], goal: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]}
static_obstacles:
  - {id: floor, shape: box, size: [4.0, 4.0, 0.05], position: [0, 0, -0.03]}
dynamic_obstacles:
  # Walks in at 1 m/s from the front right (0.9 m in 0.86 s), waits 4 s 0.76 m from the base, leaves to the left.
  - {id: body, motion: waypoints, shape: capsule, radius: 0.2, length: 1.1, human: true, speed: 1.0,
     points: [[1.4, -0.8, 0.8], [0.7, -0.3, 0.8], [2.2, 1.2, 0.8]], pauses: [0.0, 4.0, 0.0]}
  - {id: head, motion: waypoints, shape: sphere, radius: 0.12, human: true, speed: 1.0,
     points: [[1.4, -0.8, 1.62], [0.7, -0.3, 1.62], [2.2, 1.2, 1.62]], pauses: [0.0, 4.0, 0.0]}
manager: {clock: simulated, budget: work, work_budget: 20000, time_limit: 30, perception_delay: 0.05}
replanners: [MARS, DRRT, AnytimeDRRT, DRRTstar, MPRRT, {name: FromScratch, planner: RRTConnect}]
