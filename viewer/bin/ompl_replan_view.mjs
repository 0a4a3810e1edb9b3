#!/usr/bin/env node
// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// ompl_replan_view: serves the replay viewer (viewer/dist) and the replays on localhost and prints the address;
// with --screenshot, writes a PNG of the page through headless Chromium instead (docs/replay.md).
import {createServer} from 'node:http';
import {existsSync, readFileSync, readdirSync, statSync, writeFileSync} from 'node:fs';
import {basename, dirname, extname, join, relative, resolve, sep} from 'node:path';
import {fileURLToPath} from 'node:url';

import {parseReplay, ReplayError} from '../src/replay.js';

const here = dirname(fileURLToPath(import.meta.url));
const dist = resolve(here, '..', 'dist');
const LAYERS = ['robot', 'obstacles', 'perceived', 'paths', 'trace', 'grid'];

const USAGE = `usage: ompl_replan_view RESULTS_DIR_OR_REPLAY... [options]

Serves the replay viewer for the replays given (replay files, or results folders of ompl_replan_benchmark --record,
searched for replays/*.csv) on localhost and prints the address. Open it in a browser; two replays can be shown side
by side (A and B in the page).

options:
  --port N           port to listen on (default 8765; 0: any free port)
  --host ADDRESS     address to listen on (default 127.0.0.1)
  --package-path DIR a folder holding ROS packages, for package:// mesh URIs (repeatable; $ROS_PACKAGE_PATH too)
  --screenshot FILE  write a PNG of the page to FILE through headless Chromium, and exit
  --at T             with --screenshot: the episode time shown (s; default: the first collision, else the start)
  --compare N        with --screenshot: also show replay N (0-based, in the order listed) beside the first
  --size WxH         with --screenshot: the window size (default 1280x800)
  --hide LAYERS      with --screenshot: layers to hide, comma-separated (${LAYERS.join(', ')})
  --chromium PATH    the Chromium to run (default $CHROMIUM, else chromium on the PATH)
  -h, --help         this text`;

class UsageError extends Error {}

function parseArguments(argv) {
    const o = {inputs: [], port: 8765, host: '127.0.0.1', packagePaths: [], screenshot: null, at: null, compare: null,
               size: [1280, 800], hide: [], chromium: process.env.CHROMIUM || 'chromium'};
    const value = (i, name) => {
        if (i + 1 >= argv.length) throw new UsageError(`${name} needs a value`);
        return argv[i + 1];
    };
    for (let i = 0; i < argv.length; ++i) {
        const a = argv[i];
        switch (a) {
        case '-h': case '--help': o.help = true; break;
        case '--port': o.port = Number(value(i, a)); ++i;
            if (!Number.isInteger(o.port) || o.port < 0 || o.port > 65535) throw new UsageError(`--port: bad port '${argv[i]}'`);
            break;
        case '--host': o.host = value(i, a); ++i; break;
        case '--package-path': o.packagePaths.push(resolve(value(i, a))); ++i; break;
        case '--screenshot': o.screenshot = resolve(value(i, a)); ++i; break;
        case '--at': o.at = Number(value(i, a)); ++i;
            if (!Number.isFinite(o.at)) throw new UsageError(`--at: '${argv[i]}' is not a time in seconds`);
            break;
        case '--compare': o.compare = Number(value(i, a)); ++i;
            if (!Number.isInteger(o.compare) || o.compare < 0) throw new UsageError(`--compare: '${argv[i]}' is not a replay index`);
            break;
        case '--size': {
            const m = /^(\d+)x(\d+)$/.exec(value(i, a)); ++i;
            if (!m || Number(m[1]) < 200 || Number(m[2]) < 200) throw new UsageError(`--size: '${argv[i]}' is not WxH (at least 200x200)`);
            o.size = [Number(m[1]), Number(m[2])];
            break;
        }
        case '--hide': o.hide = value(i, a).split(',').filter(Boolean); ++i;
            for (const l of o.hide) if (!LAYERS.includes(l)) throw new UsageError(`--hide: unknown layer '${l}' (${LAYERS.join(', ')})`);
            break;
        case '--chromium': o.chromium = value(i, a); ++i; break;
        default:
            if (a.startsWith('-')) throw new UsageError(`unknown option '${a}'`);
            o.inputs.push(a);
        }
    }
    if (o.help) return o;
    if (!o.inputs.length) throw new UsageError('give a replay file or a results folder');
    if (o.at !== null && !o.screenshot) throw new UsageError('--at goes with --screenshot (in the page, use the timeline)');
    if (process.env.ROS_PACKAGE_PATH) o.packagePaths.push(...process.env.ROS_PACKAGE_PATH.split(':').filter(Boolean));
    return o;
}

/** The replay files of an input: the file itself, or every replays/*.csv below a folder. */
function replayFiles(input) {
    if (!existsSync(input)) throw new UsageError(`${input}: no such file or folder`);
    if (statSync(input).isFile()) return [resolve(input)];
    const found = [];
    const visit = (dir, depth) => {
        for (const name of readdirSync(dir).sort()) {
            const p = join(dir, name);
            const s = statSync(p);
            if (s.isDirectory() && depth < 4) visit(p, depth + 1);
            else if (s.isFile() && name.endsWith('.csv') && basename(dir) === 'replays') found.push(resolve(p));
        }
    };
    visit(input, 0);
    if (!found.length) throw new UsageError(`${input}: no replays/*.csv below it (record them with ompl_replan_benchmark --record)`);
    return found;
}

/** Reads and checks every replay (format version, robot files) up front, so that a bad one fails here. */
function loadEntries(files) {
    return files.map((file, k) => {
        let replay;
        try {
            replay = parseReplay(readFileSync(file, 'utf8'), file);
        } catch (e) {
            if (e instanceof ReplayError) throw new UsageError(e.message.startsWith(file) ? e.message : `${file}: ${e.message}`);
            throw e;
        }
        const robot = replay.robot;
        if (robot.kind === 'urdf' && !existsSync(robot.urdf)) {
            throw new UsageError(`${file}: the robot's URDF ${robot.urdf} cannot be found (moved? the replay names it ` +
                                 'by its absolute path at recording time)');
        }
        for (const m of robot.meshes) {
            if (!existsSync(m.file)) throw new UsageError(`${file}: mesh ${m.file} of link ${m.link} cannot be found`);
        }
        const shown = relative(process.cwd(), file);
        return {id: String(k), name: shown.startsWith('..') ? file : shown, file, replay,
                collision: replay.collisions.length ? replay.collisions[0].t : null};
    });
}

const TYPES = {'.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.css': 'text/css',
               '.map': 'application/json', '.json': 'application/json', '.csv': 'text/csv; charset=utf-8',
               '.urdf': 'application/xml', '.xml': 'application/xml', '.stl': 'model/stl', '.dae': 'model/vnd.collada+xml',
               '.obj': 'model/obj', '.png': 'image/png', '.jpg': 'image/jpeg'};

function inside(folder, file) {
    const r = relative(folder, file);
    return r !== '' && !r.startsWith('..') && !r.startsWith(sep) && !/^[a-zA-Z]:/.test(r);
}

/** The file a robot URL names: under the URDF's folder, a recorded mesh, or a package:// file. */
function robotFile(entry, kind, rest, packagePaths) {
    const robot = entry.replay.robot;
    const meshes = robot.meshes.map((m) => m.file);
    if (kind === 'urdf') {
        if (robot.kind !== 'urdf') return null;
        const folder = dirname(robot.urdf);
        const file = resolve(folder, rest);
        return inside(folder, file) || meshes.includes(file) ? file : null;
    }
    if (kind === 'package') {
        const slash = rest.indexOf('/');
        if (slash <= 0) return null;
        const [name, path] = [rest.slice(0, slash), rest.slice(slash + 1)];
        const suffix = `${sep}${name}${sep}${path}`;
        const recorded = meshes.find((m) => m.endsWith(suffix));
        if (recorded) return recorded;
        for (const root of packagePaths) {
            const file = resolve(root, name, path);
            if (inside(root, file) && existsSync(file)) return file;
        }
    }
    return null;
}

function serve(entries, options) {
    const send = (response, status, body, type = 'text/plain; charset=utf-8') => {
        response.writeHead(status, {'Content-Type': type, 'Cache-Control': 'no-store'});
        response.end(body);
    };
    const server = createServer((request, response) => {
        const url = new URL(request.url, 'http://localhost');
        const path = decodeURIComponent(url.pathname);
        let m;
        if (path === '/api/replays') {
            return send(response, 200, JSON.stringify(entries.map(({id, name, file, collision}) => ({id, name, file, collision}))),
                        TYPES['.json']);
        }
        if ((m = /^\/replay\/(\d+)$/.exec(path))) {
            const entry = entries[Number(m[1])];
            if (!entry) return send(response, 404, `no replay ${m[1]}`);
            return send(response, 200, readFileSync(entry.file), TYPES['.csv']);
        }
        if ((m = /^\/robot\/(\d+)\/(urdf|package)\/(.+)$/.exec(path))) {
            const entry = entries[Number(m[1])];
            const file = entry && robotFile(entry, m[2], m[3], options.packagePaths);
            if (!file || !existsSync(file)) {
                return send(response, 404, `${m[2] === 'package' ? 'package://' : ''}${m[3]}: not found` +
                            (m[2] === 'package' ? ' (no recorded mesh ends so; give --package-path)' : ''));
            }
            return send(response, 200, readFileSync(file), TYPES[extname(file).toLowerCase()] || 'application/octet-stream');
        }
        const file = resolve(dist, '.' + (path === '/' ? '/index.html' : path));
        if (!inside(dist, file) || !existsSync(file) || !statSync(file).isFile()) return send(response, 404, `${path}: not found`);
        return send(response, 200, readFileSync(file), TYPES[extname(file)] || 'application/octet-stream');
    });
    return new Promise((resolveServer, reject) => {
        server.once('error', reject);
        server.listen(options.port, options.host, () => resolveServer(server));
    });
}

/** An executable by name on the PATH (or the path itself when it has a slash), or null. */
function findExecutable(name) {
    const candidates = name.includes('/') ? [resolve(name)]
        : (process.env.PATH || '').split(':').filter(Boolean).map((d) => join(d, name));
    return candidates.find((c) => existsSync(c) && statSync(c).isFile()) || null;
}

async function screenshot(address, entries, options) {
    const chromium = findExecutable(options.chromium);
    if (!chromium) {
        throw new UsageError(`Chromium '${options.chromium}' not found (install it with scripts/setup.sh, or give --chromium)`);
    }
    let puppeteer;
    try {
        puppeteer = (await import('puppeteer-core')).default;
    } catch {
        throw new UsageError('--screenshot needs puppeteer-core: run scripts/setup.sh (npm ci in viewer/)');
    }
    const params = new URLSearchParams({a: entries[0].id});
    if (options.compare !== null) {
        if (!entries[options.compare]) throw new UsageError(`--compare: there is no replay ${options.compare} (${entries.length} given)`);
        params.set('b', entries[options.compare].id);
    }
    const at = options.at ?? entries[0].collision ?? entries[0].replay.frames[0].t;
    params.set('at', String(at));
    if (options.hide.length) params.set('hide', options.hide.join(','));
    const browser = await puppeteer.launch({
        executablePath: chromium, headless: true,
        args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-gpu-sandbox',
               `--window-size=${options.size[0]},${options.size[1]}`],
    }).catch((e) => {
        throw new UsageError(`cannot start Chromium ${chromium}: ${e.message}`);
    });
    try {
        const page = await browser.newPage();
        await page.setViewport({width: options.size[0], height: options.size[1]});
        await page.goto(`${address}?${params}`);
        await page.waitForFunction(() => document.body.dataset.ready === '1', {timeout: 60000});
        const error = await page.evaluate(() => document.body.dataset.error || '');
        if (error) throw new UsageError(`the page reports: ${error}`);
        writeFileSync(options.screenshot, await page.screenshot({type: 'png'}));
    } finally {
        await browser.close();
    }
    return at;
}

async function main() {
    let options;
    try {
        options = parseArguments(process.argv.slice(2));
        if (options.help) {
            console.log(USAGE);
            return 0;
        }
        if (!existsSync(join(dist, 'viewer.js'))) {
            throw new UsageError(`the viewer is not built (${dist} is missing): run scripts/setup.sh, or npm ci && npm run build in viewer/`);
        }
        const entries = loadEntries(options.inputs.flatMap(replayFiles));
        const server = await serve(entries, options.screenshot ? {...options, port: 0} : options).catch((e) => {
            throw new UsageError(`cannot listen on ${options.host}:${options.port}: ${e.message}`);
        });
        const address = `http://${options.host}:${server.address().port}/`;
        if (options.screenshot) {
            try {
                const at = await screenshot(address, entries, options);
                console.log(`${options.screenshot} (t = ${at} s)`);
            } finally {
                server.close();
            }
            return 0;
        }
        console.log(`ompl_replan_view: ${entries.length} replay${entries.length > 1 ? 's' : ''} at ${address} (Ctrl-C stops)`);
        return null;
    } catch (e) {
        if (!(e instanceof UsageError)) throw e;
        console.error(`ompl_replan_view: ${e.message}`);
        if (/^(give|unknown option|--)/.test(e.message)) console.error(USAGE.split('\n')[0]);
        return 2;
    }
}

const code = await main();
if (code !== null) process.exit(code);
