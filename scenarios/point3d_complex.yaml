# A point robot among static boxes; boxes appear on its path and move at 0.5 m/s (the paper's complex 3D case).
name: point3d_complex
seed: 1
episodes: 50
robot: {point: {dimension: 3, radius: 0.02, lower: [0, 0, 0], upper: [2, 2, 2], max_velocity: 0.5, max_acceleration: 1.0}}
start: [0.1, 0.1, 0.1]
goal: [1.9, 1.9, 1.9]
static_obstacles:
  - {shape: box, size: [0.3, 0.3, 1.6], position: [0.7, 0.7, 0.8]}
  - {shape: box, size: [0.3, 0.3, 1.6], position: [1.3, 1.3, 1.2]}
  - {shape: box, size: [1.0, 0.2, 0.2], position: [1.0, 0.4, 1.0]}
  - {shape: box, size: [0.2, 1.0, 0.2], position: [0.4, 1.2, 1.4]}
dynamic_obstacles:
  - {motion: spawn_on_path, shape: box, size: [0.25, 0.25, 0.25], times: [1.0, 2.5, 4.0, 5.5], speed: 0.5,
     region: {lower: [0, 0, 0], upper: [2, 2, 2]}}
manager:
  clock: simulated
  budget: work
  work_budget: 20000
  time_limit: 40
  resolution: 0.003          # 1 cm steps in this 3.5 m-wide space
  # The boxes random-walk and reflect off the room's walls, which no constant-velocity prediction foresees: keep
  # the protective separation from them (docs/safety.md).
  separation_from_moving_obstacles: true
replanners: [MARS, DRRT, AnytimeDRRT, DRRTstar, MPRRT, {name: FromScratch, planner: RRTConnect}]
