// SPDX-License-Identifier: BSD-3-Clause
// The timeline logic (src/timeline.js): the play clock, and what the replay shows at a time.
import {test} from 'node:test';
import assert from 'node:assert/strict';

import {parseReplay} from '../src/replay.js';
import {COLLISION_HOLD, SPEEDS, Timeline, collidingLinksAt, collisionsAt, currentEventIndex, eventList, firstCollision,
        frameAt, indexAtOrBefore, motionAt, pathIndexAt, timeRange} from '../src/timeline.js';
import {SAMPLE} from './sample.mjs';

const replay = parseReplay(SAMPLE);

test('indexAtOrBefore finds the last time at or before t', () => {
    const times = [0, 0.5, 0.5, 1, 2];
    assert.equal(indexAtOrBefore(times, -0.1), -1);
    assert.equal(indexAtOrBefore(times, 0), 0);
    assert.equal(indexAtOrBefore(times, 0.49), 0);
    assert.equal(indexAtOrBefore(times, 0.5), 2);
    assert.equal(indexAtOrBefore(times, 1.5), 3);
    assert.equal(indexAtOrBefore(times, 9), 4);
    assert.equal(indexAtOrBefore([], 1), -1);
});

test('the clock plays at its speed, pauses at the end, restarts from the start, and clamps seeks', () => {
    const clock = new Timeline(0, 2);
    assert.equal(clock.tick(1), 0);  // paused: no motion
    clock.play();
    assert.equal(clock.tick(0.5), 0.5);
    clock.setSpeed(2);
    assert.equal(clock.tick(0.5), 1.5);
    assert.equal(clock.tick(1), 2);
    assert.equal(clock.playing, false);
    clock.play();  // from the end: starts over
    assert.equal(clock.time, 0);
    assert.equal(clock.toggle(), false);
    assert.equal(clock.seek(-3), 0);
    assert.equal(clock.seek(7), 2);
    assert.equal(clock.seek(NaN), 0);
    assert.throws(() => clock.setSpeed(3), /speed 3 is not one of/);
    assert.ok(SPEEDS.includes(1));
    assert.throws(() => new Timeline(2, 1), /bad range/);
});

test('the range runs from the first frame to the last frame or event', () => {
    assert.deepEqual(timeRange(replay), [0, 1]);
    const late = parseReplay(SAMPLE.replace('event,1,goal reached,0', 'event,1.4,goal reached,0'));
    assert.deepEqual(timeRange(late), [0, 1.4]);
});

test('the frame, the path and the motion at a time', () => {
    assert.equal(frameAt(replay, -1).t, 0);
    assert.equal(frameAt(replay, 0.49).t, 0);
    assert.equal(frameAt(replay, 0.5).t, 0.5);
    assert.equal(frameAt(replay, 5).t, 1);
    assert.equal(pathIndexAt(replay, 0.39), 0);
    assert.equal(pathIndexAt(replay, 0.4), 1);
    assert.equal(motionAt(replay, 0.1), 'moving');
    assert.equal(motionAt(replay, 0.35), 'braking');
    assert.equal(motionAt(replay, 0.45), 'moving');  // the new path was switched in
    assert.equal(motionAt(replay, 0.7), 'stopped');
    assert.equal(motionAt(replay, 0.9), 'moving');
    assert.equal(motionAt(replay, 1), 'goal reached');
});

test('collisions are highlighted from their onset for COLLISION_HOLD, with the links that touched', () => {
    assert.deepEqual(collisionsAt(replay, 0.5), []);
    assert.deepEqual(collisionsAt(replay, 0.55).map((c) => c.obstacle), ['person']);
    assert.deepEqual(collidingLinksAt(replay, 0.55), ['link2']);
    assert.deepEqual(collidingLinksAt(replay, 0.7), ['link2', 'link1']);
    assert.deepEqual(collidingLinksAt(replay, 0.55 + COLLISION_HOLD + 0.01), ['link1', 'link2']);
    assert.deepEqual(collidingLinksAt(replay, 0.7 + COLLISION_HOLD), []);
    assert.equal(firstCollision(replay).t, 0.55);
    assert.equal(firstCollision(parseReplay(SAMPLE.replace(/^collision.*\n/gm, ''))), null);
});

test('the event list holds events, collisions and spawns by time, and the current entry follows the time', () => {
    const list = eventList(replay);
    assert.deepEqual(list.map((e) => [e.t, e.type]), [
        [0.2, 'SPAWN'], [0.3, 'OBSTRUCTION'], [0.3, 'STOPPING'], [0.4, 'PATH_SWITCHED'], [0.55, 'COLLISION'],
        [0.6, 'STOPPED'], [0.7, 'COLLISION'], [0.8, 'RESUMED'], [1, 'GOAL_REACHED']]);
    assert.equal(list[4].text, 'collision: link2 with person (standing still)');
    assert.equal(list[6].text, 'collision: link1, link2 with ball at 0.30 rad/s');
    assert.equal(list[3].text, 'path switched (length 1.90)');
    assert.equal(currentEventIndex(list, 0.1), -1);
    assert.equal(currentEventIndex(list, 0.3), 2);
    assert.equal(currentEventIndex(list, 0.55), 4);
    assert.equal(currentEventIndex(list, 0.65), 5);
});
