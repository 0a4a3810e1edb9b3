# The viewer's end-to-end test (tests/viewer/test_viewer_e2e.mjs): a Panda on a table, a person walking past, and a
# ball that flies through the robot's base at 1.5 m/s, which no path can avoid, so the episode has a collision with
# a link near the base (panda_link0 or panda_link1).
name: viewer_panda_collision
seed: 3
episodes: 1
robot: {urdf: panda/panda.urdf, base_link: panda_link0, tip_link: panda_link8, max_acceleration: 3.0}
start: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
goal:  [1.5, 0.3, 0.5, -1.5, 0.3, 2.0, 0.0]
static_obstacles:
  - {id: table, shape: box, size: [1.2, 1.2, 0.05], position: [0.4, 0.0, -0.03]}
dynamic_obstacles:
  - {id: ball, motion: linear, shape: sphere, radius: 0.12, from: [0.0, 1.2, 0.2], to: [0.0, -1.2, 0.2], speed: 1.5,
     start_time: 0.3}
  - {id: visitor, motion: linear, shape: capsule, radius: 0.2, length: 1.1, human: true, from: [1.4, -1.0, 0.8],
     to: [1.4, 1.0, 0.8], speed: 0.4}
manager: {clock: simulated, budget: work, work_budget: 20000, time_limit: 10}
replanners: [{name: FromScratch, planner: RRTConnect}]
