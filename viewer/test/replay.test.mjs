// SPDX-License-Identifier: BSD-3-Clause
// The replay parser (src/replay.js): what it reads from each row kind, and what it refuses.
import {test} from 'node:test';
import assert from 'node:assert/strict';

import {parseReplay, ReplayError, shapeAt, SUPPORTED_VERSIONS} from '../src/replay.js';
import {SAMPLE} from './sample.mjs';


test('reads the robot, the frames, the shapes, the paths, the events and the collisions', () => {
    const r = parseReplay(SAMPLE, 'sample');
    assert.equal(r.version, 2);
    assert.deepEqual(SUPPORTED_VERSIONS, [2]);
    assert.equal(r.robot.kind, 'urdf');
    assert.equal(r.robot.urdf, '/robots/arm/arm.urdf');
    assert.equal(r.robot.baseLink, 'base');
    assert.equal(r.robot.tipLink, 'tool');
    assert.deepEqual(r.robot.joints, ['j1', 'j2']);
    assert.deepEqual(r.robot.fixedJoints, {finger: 0.02});
    assert.deepEqual(r.robot.meshes, [{link: 'link1', file: '/robots/arm/meshes/link1.stl'}]);
    assert.equal(r.frames.length, 3);
    assert.deepEqual(r.frames[1].q, [0.1, 0.2]);
    assert.equal(r.frames[1].scaling, Infinity);
    assert.ok(Number.isNaN(r.frames[2].scaling));
    assert.deepEqual(r.frames[1].tool, [0.5, 0.1, 0.4]);
    assert.deepEqual(r.separation, [{t: 0, d: 1.5}, {t: 0.5, d: 1.2}]);
    assert.ok(Number.isNaN(r.frames[2].separation));
    assert.equal(r.frames[1].obstacles.length, 3);
    assert.deepEqual(r.frames[1].obstacles[0], {id: 'ball', scene: 'true', position: [0.8, 0, 0.5],
                                                quaternion: [1, 0, 0, 0], human: false});
    assert.equal(r.frames[1].obstacles[1].human, true);
    assert.equal(r.frames[1].obstacles[2].scene, 'perceived');
    assert.equal(r.paths.length, 2);
    assert.deepEqual(r.paths[1].waypoints, [[0.1, 0.2], [0.5, 0.5], [1, 1]]);
    assert.deepEqual(r.paths[1].tool[2], [0.5, 0.5, 0.4]);
    assert.equal(r.paths[0].tool.length, 2);
    assert.deepEqual(r.events.map((e) => e.type),
                     ['OBSTRUCTION', 'STOPPING', 'PATH_SWITCHED', 'STOPPED', 'RESUMED', 'GOAL_REACHED']);
    assert.equal(r.events[2].name, 'path switched');
    assert.equal(r.events[2].value, 1.9);
    assert.deepEqual(r.spawns, [{t: 0.2, id: 'ball', position: [1, 0, 0.5]}]);
    // Sorted by time.
    assert.deepEqual(r.collisions.map((c) => [c.t, c.obstacle, c.stopped, c.links]),
                     [[0.55, 'person', true, ['link2']], [0.7, 'ball', false, ['link1', 'link2']]]);
    assert.equal(r.metrics.replanner, 'MARS');
});

test('the shape of an obstacle is the latest one at or before the time', () => {
    const r = parseReplay(SAMPLE);
    assert.equal(shapeAt(r, 'true', 'ball', 0.2).radius, 0.1);
    assert.equal(shapeAt(r, 'true', 'ball', 0.5).radius, 0.2);
    assert.equal(shapeAt(r, 'true', 'ball', 9).radius, 0.2);
    assert.equal(shapeAt(r, 'true', 'person', 0.7).type, 'capsule');
    assert.equal(shapeAt(r, 'perceived', 'person', 0.7), null);
});

test('an inline URDF and a point robot', () => {
    const inline = parseReplay(SAMPLE.replace('robot,urdf,/robots/arm/arm.urdf',
                                              `robot,urdf_inline,${encodeURIComponent('<robot name="a, b">\n</robot>')}`));
    assert.equal(inline.robot.kind, 'urdf_inline');
    assert.equal(inline.robot.urdfText, '<robot name="a, b">\n</robot>');
    const point = parseReplay(SAMPLE.replace('robot,urdf,/robots/arm/arm.urdf', 'robot,point,2,0.05'));
    assert.equal(point.robot.kind, 'point');
    assert.equal(point.robot.dimension, 2);
    assert.equal(point.robot.radius, 0.05);
});

test('refuses a version it does not know, and replays without a version', () => {
    assert.throws(() => parseReplay(SAMPLE.replace('format,ompl_replan_replay,2', 'format,ompl_replan_replay,3'), 'x.csv'),
                  (e) => e instanceof ReplayError && /x\.csv: replay format version 3 is not supported by this viewer \(it reads version 2/.test(e.message));
    // A replay of before format version 2: its first row is a comment and then a frame.
    assert.throws(() => parseReplay('# ompl_replan episode replay: q,t,q...\nq,0,1,2\n', 'old.csv'),
                  /old\.csv: not an ompl_replan replay of a known version.*record the episode again/);
    assert.throws(() => parseReplay('', 'empty.csv'), /empty\.csv: empty file/);
    assert.throws(() => parseReplay('hello,world\n', 'h.csv'), /not an ompl_replan replay/);
    assert.throws(() => parseReplay(SAMPLE + 'format,ompl_replan_replay,2\n'), /a second 'format' row/);
});

test('names the line of a malformed row', () => {
    const lines = SAMPLE.split('\n');
    const broken = (k, text) => {
        const copy = [...lines];
        copy[k] = text;
        return copy.join('\n');
    };
    assert.throws(() => parseReplay(broken(9, 'q,0,0,zero')), /line 10: joint 2 is not a number \('zero'\)/);
    assert.throws(() => parseReplay(broken(17, 'q,-1,0,0')), /line 18: frame time -1 goes back/);
    assert.throws(() => parseReplay(broken(10, 'speed,0.25,0,1')), /line 11: a 'speed' row at t = 0.25 follows the frame at t = 0/);
    assert.throws(() => parseReplay(broken(15, 'obstacle,0,imagined,ball,1,0,0.5,1,0,0,0')), /line 16: obstacle scene 'imagined'/);
    assert.throws(() => parseReplay(broken(2, 'robot,sketch')), /line 3: unknown robot kind 'sketch'/);
    assert.throws(() => parseReplay(broken(33, 'path_tool,0.4,1,0.5,0.1,0.4')), /line 34: tool point 1 at t = 0.4 belongs to no path/);
    assert.throws(() => parseReplay(broken(31, 'path,0.4,2,0.5,0.5')), /line 32: path waypoint 2 at t = 0.4 does not follow waypoint 1/);
    assert.throws(() => parseReplay(broken(41, 'collision,0.7,ball')), /line 42: a 'collision' row needs 5 fields, this one has 2/);
    assert.throws(() => parseReplay('format,ompl_replan_replay,2\nspeed,0,0,1\n'), /line 2: a 'speed' row before the first 'q' row/);
    assert.throws(() => parseReplay('format,ompl_replan_replay,2\nrobot,point,3,0.1\n'), /the replay has no frames/);
    assert.throws(() => parseReplay(SAMPLE.replace('joints,j1,j2', 'joints,j1,j2,j3')),
                  /the robot has 3 joints but the frames hold 2 values/);
});
