// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Timeline logic of the viewer: the play clock and what a replay shows at a time. Pure functions over the object
// parseReplay() returns; no DOM.

/** Playback speeds offered (multiples of episode time). */
export const SPEEDS = [0.1, 0.25, 0.5, 1, 2, 4];

/** How long (episode seconds) a collision onset stays highlighted. */
export const COLLISION_HOLD = 0.25;

/** Index of the last element of the sorted \e times at or before \e t; -1 when t is before the first. */
export function indexAtOrBefore(times, t) {
    let lo = 0;
    let hi = times.length - 1;
    if (hi < 0 || t < times[0]) return -1;
    while (lo < hi) {
        const mid = (lo + hi + 1) >> 1;
        if (times[mid] <= t) lo = mid;
        else hi = mid - 1;
    }
    return lo;
}

/** The play clock: a time within [start, end], playing or paused, at one of SPEEDS. */
export class Timeline {
    constructor(start, end) {
        if (!(Number.isFinite(start) && Number.isFinite(end) && end >= start)) {
            throw new RangeError(`timeline: bad range [${start}, ${end}]`);
        }
        this.start = start;
        this.end = end;
        this.time = start;
        this.playing = false;
        this.speed = 1;
    }

    seek(t) {
        this.time = Math.min(this.end, Math.max(this.start, Number.isFinite(t) ? t : this.start));
        return this.time;
    }

    play() {
        if (this.time >= this.end) this.time = this.start;
        this.playing = true;
    }

    pause() {
        this.playing = false;
    }

    toggle() {
        if (this.playing) this.pause();
        else this.play();
        return this.playing;
    }

    setSpeed(speed) {
        if (!SPEEDS.includes(speed)) throw new RangeError(`timeline: speed ${speed} is not one of ${SPEEDS.join(', ')}`);
        this.speed = speed;
    }

    /** Advances by \e wallSeconds of wall time when playing; pauses at the end. Returns the time. */
    tick(wallSeconds) {
        if (!this.playing || !(wallSeconds > 0)) return this.time;
        this.seek(this.time + wallSeconds * this.speed);
        if (this.time >= this.end) this.playing = false;
        return this.time;
    }
}

/** The episode's time range: from the first frame to the last frame or event. */
export function timeRange(replay) {
    const start = replay.frames[0].t;
    let end = replay.frames[replay.frames.length - 1].t;
    for (const e of replay.events) end = Math.max(end, e.t);
    return [start, end];
}

/** The frame shown at \e t: the last at or before it (the first before the first frame). */
export function frameAt(replay, t) {
    if (!replay.frameTimes) replay.frameTimes = replay.frames.map((f) => f.t);
    return replay.frames[Math.max(0, indexAtOrBefore(replay.frameTimes, t))];
}

/** Index into replay.paths of the path followed at \e t (the latest switched in at or before t); 0 before it. */
export function pathIndexAt(replay, t) {
    return Math.max(0, indexAtOrBefore(replay.paths.map((p) => p.t), t));
}

/**
 * What the robot is doing at \e t, from the events: 'moving', 'braking' (a STOPPING was issued), 'stopped',
 * 'separation stop', 'escaping', 'goal reached' or 'failed'.
 */
export function motionAt(replay, t) {
    let state = 'moving';
    for (const e of replay.events) {
        if (e.t > t) break;
        switch (e.type) {
        case 'STOPPING': state = 'braking'; break;
        case 'SEPARATION_STOP': state = 'separation stop'; break;
        case 'STOPPED': if (state !== 'separation stop') state = 'stopped'; break;
        case 'RESUMED': case 'PATH_SWITCHED': state = 'moving'; break;
        case 'ESCAPE_STARTED': state = 'escaping'; break;
        case 'GOAL_REACHED': state = 'goal reached'; break;
        case 'FAILED': state = 'failed'; break;
        default: break;
        }
    }
    return state;
}

/** The collision onsets shown at \e t: those within COLLISION_HOLD before it. */
export function collisionsAt(replay, t) {
    return replay.collisions.filter((c) => c.t <= t + 1e-9 && t < c.t + COLLISION_HOLD);
}

/** The links touching an obstacle at \e t (each once, in the order of the onsets). */
export function collidingLinksAt(replay, t) {
    const links = [];
    for (const c of collisionsAt(replay, t)) for (const l of c.links) if (!links.includes(l)) links.push(l);
    return links;
}

/** The event list the page shows: the manager's events, collision onsets and spawns, by time. */
export function eventList(replay) {
    const list = [];
    for (const e of replay.events) {
        if (e.type === 'REPLAN_STARTED' || e.type === 'REPLAN_FINISHED') continue;
        list.push({t: e.t, kind: 'event', type: e.type, text: describeEvent(e)});
    }
    for (const c of replay.collisions) {
        list.push({t: c.t, kind: 'collision', type: 'COLLISION',
                   text: `collision: ${c.links.join(', ') || 'robot'} with ${c.obstacle}` +
                         (c.stopped ? ' (standing still)' : ` at ${c.speed.toFixed(2)} rad/s`)});
    }
    for (const s of replay.spawns) list.push({t: s.t, kind: 'spawn', type: 'SPAWN', text: `spawn: ${s.id}`});
    // Stable: equal times keep the order above.
    return list.map((x, i) => [x, i]).sort((a, b) => a[0].t - b[0].t || a[1] - b[1]).map((x) => x[0]);
}

function describeEvent(e) {
    const v = Number.isFinite(e.value) ? e.value : NaN;
    switch (e.type) {
    case 'PATH_SWITCHED': return `path switched (length ${v.toFixed(2)})`;
    case 'OBSTRUCTION': return `obstruction at s = ${v.toFixed(2)}`;
    case 'STOPPING': return Number.isFinite(v) ? `braking before s = ${v.toFixed(2)}` : 'braking';
    case 'SEPARATION_STOP': return `separation stop (person at ${v.toFixed(2)} m)`;
    default: return e.name || e.type.toLowerCase().replace(/_/g, ' ');
    }
}

/** The first collision onset, or null. */
export function firstCollision(replay) {
    return replay.collisions.length ? replay.collisions[0] : null;
}

/** Index into \e list (eventList()) of the entry current at \e t: the last at or before t; -1 before the first. */
export function currentEventIndex(list, t) {
    return indexAtOrBefore(list.map((x) => x.t), t + 1e-9);
}

/** Seconds as the page writes them. */
export function formatTime(t) {
    return `${t.toFixed(2)} s`;
}
