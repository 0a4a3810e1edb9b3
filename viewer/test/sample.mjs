// SPDX-License-Identifier: BSD-3-Clause
// A small replay (format version 2) for the parser and timeline tests.
export const SAMPLE = `format,ompl_replan_replay,2
# comment
robot,urdf,/robots/arm/arm.urdf
robot_name,arm
base_link,base
tip_link,tool
joints,j1,j2
fixed_joint,finger,0.02
mesh,link1,/robots/arm/meshes/link1.stl
q,0,0,0
speed,0,0,1
tool,0,0.5,0,0.4
separation,0,1.5
shape,0,true,ball,sphere,0.1,0,0,0,0,
shape,0,true,person,capsule,0.2,1.1,0,0,0,
obstacle,0,true,ball,1,0,0.5,1,0,0,0,0,0,0,0,0,0,0,0
obstacle,0,true,person,2,0,0.8,1,0,0,0,0,0,0,0,0,0,0,1
q,0.5,0.1,0.2
speed,0.5,0.3,inf
tool,0.5,0.5,0.1,0.4
separation,0.5,1.2
shape,0.5,true,ball,sphere,0.2,0,0,0,0,
obstacle,0.5,true,ball,0.8,0,0.5,1,0,0,0,-0.4,0,0,0,0,0,0.5,0
obstacle,0.5,true,person,2,0,0.8,1,0,0,0,0,0,0,0,0,0,0.5,1
obstacle,0.5,perceived,person,2,0,0.8,1,0,0,0,0,0,0,0,0,0,0.45,1
q,1,0.2,0.4
speed,1,0,nan
tool,1,0.5,0.2,0.4
path,0,0,0,0
path,0,1,1,1
path,0.4,0,0.1,0.2
path,0.4,1,0.5,0.5
path,0.4,2,1,1
path_tool,0,0,0.5,0,0.4
path_tool,0,1,0.5,0.5,0.4
path_tool,0.4,0,0.5,0.1,0.4
path_tool,0.4,1,0.5,0.3,0.4
path_tool,0.4,2,0.5,0.5,0.4
event,0.3,obstruction,0.4
event,0.3,stopping,0.4
event,0.4,path switched,1.9
event,0.6,stopped,0
event,0.8,resumed,0
event,1,goal reached,0
spawn,0.2,ball,1,0,0.5
collision,0.7,ball,0.3,0,link1;link2
collision,0.55,person,0,1,link2
metrics,replanner,MARS
metrics,success,0
`;
