# A Panda inside a fenced cell (walls, corner posts, a table) reaching into a shelf compartment beside it, with
# spheres appearing on its remaining path: static clutter all around, so most collision checks come close to
# something (issue 15's cluttered cell; docs/benchmarks.md).
name: panda_shelf_cage
seed: 1
episodes: 50
robot:
  urdf: panda/panda.urdf
  base_link: panda_link0
  tip_link: panda_link8
  max_acceleration: 3.0
start: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
goal:  [1.5, 0.3, 0.5, -1.5, 0.3, 2.0, 0.0]
static_obstacles:
  - {id: table, shape: box, size: [1.6, 2.0, 0.05], position: [0.1, 0.1, -0.03]}
  # the fence: four walls and the corner posts
  - {id: wall_back, shape: box, size: [0.02, 2.0, 1.4], position: [-0.75, 0.1, 0.7]}
  - {id: wall_front, shape: box, size: [0.02, 2.0, 1.4], position: [0.95, 0.1, 0.7]}
  - {id: wall_right, shape: box, size: [1.7, 0.02, 1.4], position: [0.1, -0.9, 0.7]}
  - {id: wall_left, shape: box, size: [1.7, 0.02, 1.4], position: [0.1, 1.1, 0.7]}
  - {id: post_1, shape: cylinder, radius: 0.04, length: 1.4, position: [0.9, -0.85, 0.7]}
  - {id: post_2, shape: cylinder, radius: 0.04, length: 1.4, position: [0.9, 1.05, 0.7]}
  - {id: post_3, shape: cylinder, radius: 0.04, length: 1.4, position: [-0.7, -0.85, 0.7]}
  - {id: post_4, shape: cylinder, radius: 0.04, length: 1.4, position: [-0.7, 1.05, 0.7]}
  # the shelf the goal reaches into (its compartment: x in [-0.5, 0], y from 0.56 to the back, z in [0.43, 0.85])
  - {id: shelf_bottom, shape: box, size: [0.5, 0.45, 0.02], position: [-0.25, 0.78, 0.42]}
  - {id: shelf_top, shape: box, size: [0.5, 0.45, 0.02], position: [-0.25, 0.78, 0.86]}
  - {id: shelf_back, shape: box, size: [0.5, 0.02, 0.46], position: [-0.25, 1.01, 0.64]}
  - {id: shelf_side_1, shape: box, size: [0.02, 0.45, 0.46], position: [-0.51, 0.78, 0.64]}
  - {id: shelf_side_2, shape: box, size: [0.02, 0.45, 0.46], position: [0.01, 0.78, 0.64]}
  - {id: shelf_lower, shape: box, size: [0.5, 0.45, 0.02], position: [-0.25, 0.78, 0.15]}
dynamic_obstacles:
  - {motion: spawn_on_path, shape: sphere, radius: 0.08, times: [0.5, 1.5, 2.5], speed: 0.0}
manager: {execution_rate: 500, check_rate: 100, replan_period: 0.1, lookahead: 1.1, clock: simulated,
          budget: work, work_budget: 20000, time_limit: 30}
replanners: [MARS, DRRT, AnytimeDRRT, DRRTstar, MPRRT, {name: FromScratch, planner: RRTConnect}]
