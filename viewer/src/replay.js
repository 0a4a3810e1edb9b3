// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// Reads an ompl_replan episode replay (docs/replay.md) into plain arrays. No DOM, no three.js: node's test runner
// runs it as it is.

/** The replay format versions this viewer reads. */
export const SUPPORTED_VERSIONS = [2];

export class ReplayError extends Error {
    constructor(message) {
        super(message);
        this.name = 'ReplayError';
    }
}

/** C++ streams write infinities and NaN as 'inf', '-inf' and 'nan' (or '-nan'). */
const SPECIAL = {'inf': Infinity, '+inf': Infinity, '-inf': -Infinity, 'nan': NaN, '-nan': NaN};

function number(cell, what, line) {
    const text = (cell ?? '').trim().toLowerCase();
    if (text in SPECIAL) return SPECIAL[text];
    const v = Number(text);
    if (text === '' || Number.isNaN(v)) {
        throw new ReplayError(`line ${line}: ${what} is not a number ('${cell ?? ''}')`);
    }
    return v;
}

function numbers(cells, what, line) {
    return cells.map((c, k) => number(c, `${what} ${k + 1}`, line));
}

function need(cells, count, kind, line) {
    if (cells.length < count) {
        throw new ReplayError(`line ${line}: a '${kind}' row needs ${count - 1} fields, this one has ${cells.length - 1}`);
    }
}

/**
 * Parses the text of a replay. Throws ReplayError, naming the line, for a file that is not a replay, a format version
 * this viewer does not read, or a malformed row. Rows of kinds it does not know are skipped (a later minor addition).
 */
export function parseReplay(text, name = 'replay') {
    const lines = text.split(/\r?\n/);
    const replay = {
        name,
        version: null,
        robot: {kind: 'none', urdf: '', urdfText: '', dimension: 0, radius: 0, name: '', baseLink: '', tipLink: '',
                joints: [], fixedJoints: {}, meshes: []},
        frames: [],
        separation: [],
        shapes: [],
        paths: [],
        events: [],
        spawns: [],
        collisions: [],
        metrics: {},
    };
    let frame = null;
    let path = null;
    let toolPath = -1;
    for (let i = 0; i < lines.length; ++i) {
        const line = i + 1;
        const raw = lines[i];
        if (raw === '' || raw.startsWith('#')) continue;
        const cells = raw.split(',');
        const kind = cells[0];
        if (replay.version === null) {
            if (kind !== 'format' || cells[1] !== 'ompl_replan_replay') {
                throw new ReplayError(`${name}: not an ompl_replan replay of a known version: its first row is not ` +
                    `'format,ompl_replan_replay,VERSION' (replays recorded before format version 2 have none; ` +
                    `record the episode again with ompl_replan_benchmark --record)`);
            }
            const version = Number(cells[2]);
            if (!SUPPORTED_VERSIONS.includes(version)) {
                throw new ReplayError(`${name}: replay format version ${cells[2]} is not supported by this viewer ` +
                    `(it reads version ${SUPPORTED_VERSIONS.join(', ')}; see docs/replay.md)`);
            }
            replay.version = version;
            continue;
        }
        switch (kind) {
        case 'robot': {
            need(cells, 2, kind, line);
            const r = replay.robot;
            r.kind = cells[1];
            if (r.kind === 'urdf') {
                need(cells, 3, kind, line);
                r.urdf = cells.slice(2).join(',');
            } else if (r.kind === 'urdf_inline') {
                need(cells, 3, kind, line);
                r.urdfText = decodeURIComponent(cells[2]);
            } else if (r.kind === 'point') {
                need(cells, 4, kind, line);
                r.dimension = number(cells[2], 'the dimension', line);
                r.radius = number(cells[3], 'the radius', line);
            } else if (r.kind === 'none') {
                r.source = decodeURIComponent(cells[2] ?? '');
            } else {
                throw new ReplayError(`line ${line}: unknown robot kind '${r.kind}' (urdf, urdf_inline, point or none)`);
            }
            break;
        }
        case 'robot_name': replay.robot.name = cells[1] ?? ''; break;
        case 'base_link': replay.robot.baseLink = cells[1] ?? ''; break;
        case 'tip_link': replay.robot.tipLink = cells[1] ?? ''; break;
        case 'joints': replay.robot.joints = cells.slice(1); break;
        case 'fixed_joint':
            need(cells, 3, kind, line);
            replay.robot.fixedJoints[cells[1]] = number(cells[2], 'the joint value', line);
            break;
        case 'mesh':
            need(cells, 3, kind, line);
            replay.robot.meshes.push({link: cells[1], file: cells.slice(2).join(',')});
            break;
        case 'q': {
            need(cells, 2, kind, line);
            const t = number(cells[1], 'the time', line);
            if (frame && t < frame.t) {
                throw new ReplayError(`line ${line}: frame time ${t} goes back (the previous frame is at ${frame.t})`);
            }
            frame = {t, q: numbers(cells.slice(2), 'joint', line), speed: NaN, scaling: NaN, tool: null,
                     separation: NaN, obstacles: []};
            replay.frames.push(frame);
            break;
        }
        case 'speed':
        case 'tool':
        case 'separation':
        case 'obstacle': {
            if (!frame) throw new ReplayError(`line ${line}: a '${kind}' row before the first 'q' row`);
            const t = number(cells[1], 'the time', line);
            if (t !== frame.t) {
                throw new ReplayError(`line ${line}: a '${kind}' row at t = ${t} follows the frame at t = ${frame.t}`);
            }
            if (kind === 'speed') {
                need(cells, 4, kind, line);
                frame.speed = number(cells[2], 'the joint speed', line);
                frame.scaling = number(cells[3], 'the speed scaling', line);
            } else if (kind === 'tool') {
                need(cells, 5, kind, line);
                frame.tool = numbers(cells.slice(2, 5), 'tool coordinate', line);
            } else if (kind === 'separation') {
                need(cells, 3, kind, line);
                frame.separation = number(cells[2], 'the separation', line);
                replay.separation.push({t, d: frame.separation});
            } else {
                need(cells, 8, kind, line);
                const scene = cells[2];
                if (scene !== 'true' && scene !== 'perceived') {
                    throw new ReplayError(`line ${line}: obstacle scene '${scene}' is neither 'true' nor 'perceived'`);
                }
                const v = numbers(cells.slice(4, 11), 'pose value', line);
                frame.obstacles.push({
                    id: cells[3], scene, position: v.slice(0, 3), quaternion: v.slice(3, 7),
                    human: cells.length > 18 ? cells[18] === '1' : false,
                });
            }
            break;
        }
        case 'shape': {
            need(cells, 11, kind, line);
            const v = numbers(cells.slice(5, 10), 'shape value', line);
            replay.shapes.push({t: number(cells[1], 'the time', line), scene: cells[2], id: cells[3], type: cells[4],
                                radius: v[0], length: v[1], size: v.slice(2, 5), file: cells.slice(10).join(',')});
            break;
        }
        case 'path': {
            need(cells, 3, kind, line);
            const t = number(cells[1], 'the time', line);
            const k = number(cells[2], 'the waypoint index', line);
            if (k === 0) {
                path = {t, waypoints: [], tool: []};
                replay.paths.push(path);
            } else if (!path || path.t !== t || path.waypoints.length !== k) {
                throw new ReplayError(`line ${line}: path waypoint ${k} at t = ${t} does not follow waypoint ${k - 1}`);
            }
            path.waypoints.push(numbers(cells.slice(3), 'joint', line));
            break;
        }
        case 'path_tool': {
            need(cells, 6, kind, line);
            const t = number(cells[1], 'the time', line);
            const k = number(cells[2], 'the index', line);
            // Written in the order of the 'path' rows: index 0 starts the next path.
            if (k === 0) ++toolPath;
            const target = replay.paths[toolPath];
            if (!target || target.t !== t || target.tool.length !== k) {
                throw new ReplayError(`line ${line}: tool point ${k} at t = ${t} belongs to no path`);
            }
            target.tool.push(numbers(cells.slice(3, 6), 'tool coordinate', line));
            break;
        }
        case 'event':
            need(cells, 4, kind, line);
            // manager::toString(EventType) writes 'path switched'; the type is its enumerator, PATH_SWITCHED.
            replay.events.push({t: number(cells[1], 'the time', line), name: cells[2],
                                type: cells[2].trim().toUpperCase().replace(/[ -]+/g, '_'),
                                value: number(cells[3], 'the value', line)});
            break;
        case 'spawn':
            need(cells, 6, kind, line);
            replay.spawns.push({t: number(cells[1], 'the time', line), id: cells[2],
                                position: numbers(cells.slice(3, 6), 'coordinate', line)});
            break;
        case 'collision':
            need(cells, 6, kind, line);
            replay.collisions.push({t: number(cells[1], 'the time', line), obstacle: cells[2],
                                    speed: number(cells[3], 'the speed', line), stopped: cells[4] === '1',
                                    links: cells[5] === '' ? [] : cells[5].split(';')});
            break;
        case 'metrics':
            need(cells, 3, kind, line);
            replay.metrics[cells[1]] = cells.slice(2).join(',');
            break;
        case 'format':
            throw new ReplayError(`line ${line}: a second 'format' row`);
        default:
            break;
        }
    }
    if (replay.version === null) {
        throw new ReplayError(`${name}: empty file, not an ompl_replan replay`);
    }
    if (replay.frames.length === 0) {
        throw new ReplayError(`${name}: the replay has no frames ('q' rows)`);
    }
    const dimension = replay.frames[0].q.length;
    if (replay.robot.joints.length && replay.robot.joints.length !== dimension) {
        throw new ReplayError(`${name}: the robot has ${replay.robot.joints.length} joints but the frames hold ` +
            `${dimension} values`);
    }
    replay.collisions.sort((a, b) => a.t - b.t);
    return replay;
}

/** The shape of obstacle \e id in \e scene at time \e t: the latest 'shape' row at or before t (or the first one). */
export function shapeAt(replay, scene, id, t) {
    let found = null;
    for (const s of replay.shapes) {
        if (s.scene !== scene || s.id !== id) continue;
        if (s.t <= t || !found) found = s;
        if (s.t > t) break;
    }
    return found;
}
