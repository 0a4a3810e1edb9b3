// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// End-to-end test of the replay viewer in headless Chromium (puppeteer-core): records a Panda episode with a
// collision (panda_collision.yaml) with the built benchmark tool, serves it with ompl_replan_view, clicks the first
// collision in the event list and checks that the page shows that instant (the time, the current event, the contact
// label, the touching link coloured), that the robot is drawn (the canvas differs with and without the robot layer),
// that `ompl_replan_view --screenshot` writes a PNG with the robot in it, that bad input is refused, and that
// scripts/plot_results.py --replay draws the arm replay.
//
//   node --test tests/viewer/      (from the project root; $OMPL_REPLAN_BUILD_DIR, $OMPL_REPLAN_ROBOTS_DIR, $CHROMIUM)
import {test, before, after} from 'node:test';
import assert from 'node:assert/strict';
import {execFileSync, spawn} from 'node:child_process';
import {existsSync, mkdtempSync, readFileSync, readdirSync, rmSync} from 'node:fs';
import {tmpdir} from 'node:os';
import {dirname, join, resolve} from 'node:path';
import {fileURLToPath} from 'node:url';

import {decodePng, countDifferent, countPixels} from './png.mjs';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
const require = (await import('node:module')).createRequire(join(root, 'viewer', 'package.json'));
const puppeteer = require('puppeteer-core');
const {parseReplay} = await import(join(root, 'viewer', 'src', 'replay.js'));

const build = process.env.OMPL_REPLAN_BUILD_DIR || join(root, 'build');
const tool = join(build, 'demos', 'ompl_replan_benchmark');
const robots = process.env.OMPL_REPLAN_ROBOTS_DIR || join(root, '..', 'shared', 'robots');
const chromium = process.env.CHROMIUM || '/usr/bin/chromium';
const view = join(root, 'scripts', 'ompl_replan_view');
const CONTACT = '#e0242b';
const ROBOT = '#aab2bd';
const BACKGROUND = [0xf3, 0xf4, 0xf6];

let work, replayFile, replay, server, address, browser;

before(async () => {
    assert.ok(existsSync(tool), `${tool} is not built (scripts/build.sh --target ompl_replan_benchmark)`);
    assert.ok(existsSync(chromium), `${chromium} not found (scripts/setup.sh installs chromium; or set $CHROMIUM)`);
    work = mkdtempSync(join(tmpdir(), 'ompl_replan_viewer_'));
    execFileSync(tool, [join(root, 'tests', 'viewer', 'panda_collision.yaml'), '--record', '--quiet', '--out', work],
                 {env: {...process.env, OMPL_REPLAN_ROBOTS_DIR: robots}, stdio: ['ignore', 'ignore', 'inherit']});
    const files = readdirSync(join(work, 'replays'));
    assert.equal(files.length, 1, `one replay expected, got ${files}`);
    replayFile = join(work, 'replays', files[0]);
    replay = parseReplay(readFileSync(replayFile, 'utf8'), replayFile);
    assert.ok(replay.collisions.length > 0, 'the recorded episode has no collision (panda_collision.yaml should make one)');

    server = spawn(view, [work, '--port', '0'], {stdio: ['ignore', 'pipe', 'inherit']});
    address = await new Promise((resolveAddress, reject) => {
        let text = '';
        server.stdout.on('data', (d) => {
            text += d;
            const m = /(http:\/\/127\.0\.0\.1:\d+\/)/.exec(text);
            if (m) resolveAddress(m[1]);
        });
        server.on('exit', (code) => reject(new Error(`ompl_replan_view exited (${code}) before printing its address`)));
    });
    browser = await puppeteer.launch({executablePath: chromium, headless: true,
                                      args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader']});
});

after(async () => {
    if (browser) await browser.close();
    if (server) server.kill();
    if (work) rmSync(work, {recursive: true, force: true});
});

async function openPage(query = '') {
    const page = await browser.newPage();
    await page.setViewport({width: 1200, height: 800});
    const messages = [];
    page.on('pageerror', (e) => messages.push(String(e)));
    await page.goto(address + query);
    await page.waitForFunction(() => document.body.dataset.ready === '1', {timeout: 60000});
    const error = await page.evaluate(() => document.body.dataset.error || '');
    assert.equal(error, '', 'the page shows an error');
    assert.deepEqual(messages, []);
    return page;
}

function robotPixels(png) {
    const image = decodePng(png);
    return countPixels(image, (r, g, b) => Math.abs(r - BACKGROUND[0]) > 8 || Math.abs(g - BACKGROUND[1]) > 8 ||
                                          Math.abs(b - BACKGROUND[2]) > 8);
}

test('jumping to the first collision shows that instant: the event, the contact and the link that touched', async () => {
    const first = replay.collisions[0];
    const page = await openPage();
    const before = await page.evaluate(() => window.viewer.state());
    assert.equal(before.time, replay.frames[0].t);
    assert.deepEqual(before.panes[0].highlighted, []);

    // The first collision entry of the event list, clicked.
    const items = await page.$$('.events li.collision');
    assert.equal(items.length, replay.collisions.length);
    await items[0].click();
    const state = await page.evaluate(() => window.viewer.state());
    assert.equal(state.time, first.t);
    assert.equal(state.playing, false);
    const pane = state.panes[0];
    assert.equal(pane.currentEvent.kind, 'collision');
    assert.equal(pane.currentEvent.t, first.t);
    const current = await page.$eval('.events li.current', (li) => li.textContent);
    assert.match(current, new RegExp(`collision: ${first.links.join(', ')} with ${first.obstacle}`));
    const contact = await page.$eval('.contact', (e) => (e.hidden ? '' : e.textContent));
    assert.match(contact, new RegExp(`${first.links[0]}.*${first.obstacle}`));
    assert.deepEqual(pane.highlighted, first.links);
    // The touching links are in the contact colour, the others are not.
    for (const [link, colour] of Object.entries(pane.linkColours)) {
        if (colour === null) continue;
        assert.equal(colour, first.links.includes(link) ? CONTACT : ROBOT, link);
    }
    assert.ok(first.links.every((l) => pane.linkColours[l] === CONTACT));
    const clock = await page.$eval('#clock', (e) => e.textContent);
    assert.match(clock, new RegExp(`^${first.t.toFixed(2)} s`));

    // The robot is drawn: with every other layer off, the canvas has robot pixels; with the robot off too, none.
    for (const layer of ['obstacles', 'perceived', 'paths', 'trace', 'grid']) {
        await page.click(`#layers label:nth-child(${['robot', 'obstacles', 'perceived', 'paths', 'trace', 'grid'].indexOf(layer) + 1}) input`);
    }
    // What the canvas holds (WebGL's drawing buffer, without the labels over it).
    const canvasPng = async () => Buffer.from(
        (await page.$eval('.view canvas', (c) => c.toDataURL('image/png'))).replace(/^data:image\/png;base64,/, ''), 'base64');
    const withRobot = robotPixels(await canvasPng());
    await page.click('#layers label:nth-child(1) input');
    const withoutRobot = robotPixels(await canvasPng());
    const area = await page.$eval('.view canvas', (c) => c.width * c.height);
    // (The Panda takes about 0.7 % of the canvas in this view; without its meshes it would take none.)
    assert.ok(withRobot > 0.002 * area, `only ${withRobot} robot pixels of ${area}`);
    assert.equal(withoutRobot, 0, 'pixels drawn without any layer');
    await page.close();
});

test('the screenshot command writes the instant asked for, with the robot drawn', () => {
    const first = replay.collisions[0];
    const shot = (name, hide) => {
        const file = join(work, name);
        const out = execFileSync(view, [replayFile, '--screenshot', file, '--at', String(first.t), '--size', '1000x700',
                                        '--hide', hide], {encoding: 'utf8'});
        assert.match(out, new RegExp(`t = ${first.t} s`));
        return decodePng(readFileSync(file));
    };
    const robotOnly = shot('robot.png', 'obstacles,perceived,paths,trace,grid');
    const nothing = shot('none.png', 'robot,obstacles,perceived,paths,trace,grid');
    assert.equal(robotOnly.width, 1000);
    assert.equal(robotOnly.height, 700);
    // The robot is what differs (the page around the canvas is the same), and a link is in the contact colour.
    const robot = countDifferent(robotOnly, nothing);
    assert.ok(robot > 0.002 * 1000 * 700, `only ${robot} pixels differ with and without the robot`);
    const red = (image) => countPixels(image, (r, g, b) => r > 170 && g < 90 && b < 90);
    assert.ok(red(robotOnly) - red(nothing) > 100, 'no link in the contact colour');
});

test('ompl_replan_view refuses a replay of an unknown version, a missing file and a URDF that is gone', () => {
    const run = (args) => {
        try {
            execFileSync(view, args, {encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe']});
        } catch (e) {
            return {status: e.status, stderr: e.stderr};
        }
        return {status: 0, stderr: ''};
    };
    const text = readFileSync(replayFile, 'utf8');
    const future = join(work, 'future.csv');
    execFileSync('sh', ['-c', `sed 's/^format,ompl_replan_replay,2$/format,ompl_replan_replay,99/' "$0" > "$1"`, replayFile, future]);
    let r = run([future]);
    assert.equal(r.status, 2);
    assert.match(r.stderr, /replay format version 99 is not supported by this viewer \(it reads version 2/);
    r = run([join(work, 'missing.csv')]);
    assert.equal(r.status, 2);
    assert.match(r.stderr, /missing\.csv: no such file or folder/);
    const moved = join(work, 'moved.csv');
    execFileSync('sh', ['-c', `sed 's#^robot,urdf,.*#robot,urdf,/nonexistent/panda.urdf#' "$0" > "$1"`, replayFile, moved]);
    r = run([moved]);
    assert.equal(r.status, 2);
    assert.match(r.stderr, /the robot's URDF \/nonexistent\/panda\.urdf cannot be found/);
    assert.ok(text.startsWith('format,ompl_replan_replay,2\n'));
});

test('plot_results.py --replay draws the arm replay (the tool path with the obstacles) and refuses a later format', () => {
    const plot = join(root, 'scripts', 'plot_results.py');
    const out = execFileSync(plot, ['--replay', replayFile, '--out', work], {encoding: 'utf8'});
    const file = out.trim().split('\n').pop();
    assert.match(file, /replay_.*\.png$/);
    const image = decodePng(readFileSync(file));
    assert.ok(image.width > 300 && image.height > 300);
    // The executed tool path is drawn in matplotlib's tab:red (214, 39, 40).
    assert.ok(countPixels(image, (r, g, b) => r > 190 && g < 70 && b < 70) > 50, 'no executed tool path in the picture');
    const future = join(work, 'future_plot.csv');
    execFileSync('sh', ['-c', `sed 's/^format,ompl_replan_replay,2$/format,ompl_replan_replay,99/' "$0" > "$1"`, replayFile, future]);
    assert.throws(() => execFileSync(plot, ['--replay', future, '--out', work], {stdio: ['ignore', 'pipe', 'pipe']}),
                  (e) => e.status === 1 && /replay format ompl_replan_replay,99 is not supported/.test(String(e.stderr)));
});
