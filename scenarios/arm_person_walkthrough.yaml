# The project's arm while a person (head, torso, arms, legs: spheres and capsules, each marked human: speed and
# separation monitoring applies) walks through the cell at 1 m/s, perceived with a 50 ms delay.
name: arm_person_walkthrough
seed: 1
episodes: 50
robot: {builtin: arm, max_acceleration: 3.0}
queries:
  - {start: [-1.2, -1.6, 1.4, -1.4, -1.57, 0.0], goal: [1.2, -1.2, 1.0, -1.4, -1.57, 0.0]}
  - {start: [1.2, -1.2, 1.0, -1.4, -1.57, 0.0], goal: [-1.2, -1.6, 1.4, -1.4, -1.57, 0.0]}
static_obstacles:
  - {id: floor, shape: box, size: [3.0, 3.0, 0.05], position: [0, 0, -0.03]}
dynamic_obstacles:
  - {id: head,  motion: linear, shape: sphere, radius: 0.12, from: [0.6, -1.5, 1.6], to: [0.6, 1.5, 1.6], speed: 1.0, start_time: 0.3, human: true}
  - {id: torso, motion: linear, shape: capsule, radius: 0.2, length: 0.4, from: [0.6, -1.5, 1.1], to: [0.6, 1.5, 1.1], speed: 1.0, start_time: 0.3, human: true}
  - {id: arm_l, motion: linear, shape: sphere, radius: 0.1, from: [0.35, -1.5, 1.1], to: [0.35, 1.5, 1.1], speed: 1.0, start_time: 0.3, human: true}
  - {id: arm_r, motion: linear, shape: sphere, radius: 0.1, from: [0.85, -1.5, 1.1], to: [0.85, 1.5, 1.1], speed: 1.0, start_time: 0.3, human: true}
  - {id: legs,  motion: linear, shape: capsule, radius: 0.18, length: 0.5, from: [0.6, -1.5, 0.45], to: [0.6, 1.5, 0.45], speed: 1.0, start_time: 0.3, human: true}
manager: {clock: simulated, budget: work, work_budget: 20000, time_limit: 30, perception_delay: 0.05}
replanners: [MARS, DRRT, AnytimeDRRT, DRRTstar, MPRRT, {name: FromScratch, planner: RRTConnect}]
