// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The page: one or two episodes side by side on one timeline. URL parameters: a, b (replay ids of the server's
// /api/replays), at (seconds), hide (comma-separated layers: robot, obstacles, perceived, paths, trace, grid),
// speed (a playback speed), play (1: start playing).
import {parseReplay} from './replay.js';
import {Pane} from './pane.js';
import {Chart} from './chart.js';
import {SPEEDS, Timeline, collisionsAt, currentEventIndex, eventList, formatTime, frameAt, motionAt, pathIndexAt,
        timeRange} from './timeline.js';

const LAYERS = ['robot', 'obstacles', 'perceived', 'paths', 'trace', 'grid'];
const $ = (selector, root = document) => root.querySelector(selector);

function element(tag, attributes = {}, ...children) {
    const e = document.createElement(tag);
    for (const [k, v] of Object.entries(attributes)) {
        if (k === 'class') e.className = v;
        else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
        else e.setAttribute(k, v);
    }
    for (const c of children) e.append(c);
    return e;
}

function showWarning(message) {
    const box = $('#warning');
    box.hidden = false;
    box.textContent = (box.textContent ? box.textContent + '\n' : '') + message;
}

function showError(message) {
    const box = $('#error');
    box.hidden = false;
    box.textContent = (box.textContent ? box.textContent + '\n' : '') + message;
    document.body.dataset.error = box.textContent;
}

async function fetchText(url, what) {
    const response = await fetch(url);
    const text = await response.text();
    if (!response.ok) throw new Error(`${what}: ${text || response.statusText}`);
    return text;
}

class EpisodeView {
    constructor(root, entry, replay, size) {
        this.entry = entry;
        this.replay = replay;
        this.events = eventList(replay);
        const m = replay.metrics;
        const title = `${m.replanner || entry.name} · seed ${m.seed ?? '?'} · ${m.final_state || ''}`;
        this.status = element('span', {class: 'status'});
        this.contact = element('div', {class: 'contact'});
        const view = element('div', {class: 'view'});
        this.list = element('ol', {class: 'events'});
        this.chartCanvas = element('canvas', {class: 'chart', width: size.width, height: 110});
        root.append(element('div', {class: 'pane-title', title: entry.file}, title, ' ', this.status),
                    view, this.chartCanvas, this.list);
        view.append(this.contact);
        this.pane = new Pane(view, replay, {robotUrl: `robot/${entry.id}/urdf/`, packageUrl: `robot/${entry.id}/package/`,
                                            width: size.width, height: size.height});
        this.items = this.events.map((e) => {
            const li = element('li', {class: e.kind, 'data-time': String(e.t)},
                               element('span', {class: 'time'}, formatTime(e.t)), ' ', e.text);
            li.addEventListener('click', () => window.viewer.seek(e.t, {pause: true}));
            this.list.append(li);
            return li;
        });
    }

    setTime(t) {
        this.pane.setTime(t);
        this.chart.setTime(t);
        const current = currentEventIndex(this.events, t);
        this.items.forEach((li, k) => li.classList.toggle('current', k === current));
        if (current >= 0) {
            // Keeps the current entry in the list's view without scrolling the page.
            const li = this.items[current];
            const top = li.offsetTop - this.list.offsetTop;
            if (top < this.list.scrollTop || top + li.offsetHeight > this.list.scrollTop + this.list.clientHeight) {
                this.list.scrollTop = Math.max(0, top - this.list.clientHeight / 2);
            }
        }
        const motion = motionAt(this.replay, t);
        this.status.textContent = motion;
        this.status.dataset.motion = motion.replace(/ /g, '-');
        const frame = frameAt(this.replay, t);
        const contacts = collisionsAt(this.replay, t);
        this.contact.textContent = contacts.map((c) => `contact: ${c.links.join(', ')} – ${c.obstacle}`).join('\n');
        this.contact.hidden = contacts.length === 0;
        this.pane.info = {scaling: frame.scaling, path: pathIndexAt(this.replay, t)};
    }

    state() {
        const current = currentEventIndex(this.events, this.pane.time);
        return {
            name: this.entry.name, time: this.pane.time, motion: motionAt(this.replay, this.pane.time),
            highlighted: this.pane.highlighted, currentEvent: current >= 0 ? this.events[current] : null,
            currentEventText: current >= 0 ? this.items[current].textContent : null,
            contactText: this.contact.hidden ? '' : this.contact.textContent, errors: this.pane.errors,
            linkColours: Object.fromEntries([...this.pane.linkMaterials.keys()].map((n) => [n, this.pane.linkColour(n)])),
        };
    }
}

async function main() {
    const params = new URLSearchParams(location.search);
    const entries = JSON.parse(await fetchText('api/replays', 'the list of replays'));
    const selects = ['a', 'b'].map((key) => {
        const select = $(`#select-${key}`);
        if (key === 'b') select.append(element('option', {value: ''}, '(none)'));
        for (const e of entries) select.append(element('option', {value: e.id}, e.name));
        select.value = params.get(key) ?? (key === 'a' ? entries[0]?.id ?? '' : '');
        select.addEventListener('change', () => {
            params.set(key, select.value);
            params.delete('at');
            location.search = params.toString();
        });
        return select;
    });
    const hidden = new Set((params.get('hide') || '').split(',').filter(Boolean));
    for (const layer of hidden) if (!LAYERS.includes(layer)) showError(`unknown layer '${layer}' in hide= (${LAYERS.join(', ')})`);
    const chosen = selects.map((s) => entries.find((e) => e.id === s.value)).filter(Boolean);
    if (!chosen.length) throw new Error('no replay to show');

    const replays = await Promise.all(chosen.map(async (e) => parseReplay(await fetchText(`replay/${e.id}`, e.name), e.name)));
    const panes = $('#panes');
    const width = Math.max(320, Math.floor((panes.clientWidth - 12 * (chosen.length - 1)) / chosen.length));
    const height = Math.max(260, Math.min(Math.floor(width * 0.7), window.innerHeight - 330));
    const views = chosen.map((e, k) => {
        const root = element('section', {class: 'pane'});
        panes.append(root);
        return new EpisodeView(root, e, replays[k], {width, height});
    });

    const ranges = replays.map(timeRange);
    const timeline = new Timeline(Math.min(...ranges.map((r) => r[0])), Math.max(...ranges.map((r) => r[1])));
    for (const v of views) {
        v.chart = new Chart(v.chartCanvas, v.replay, [timeline.start, timeline.end], (t) => window.viewer.seek(t));
    }

    const slider = $('#scrub');
    slider.min = String(timeline.start);
    slider.max = String(timeline.end);
    slider.step = '0.001';
    const clock = $('#clock');
    const playButton = $('#play');
    const speed = $('#speed');
    for (const s of SPEEDS) speed.append(element('option', {value: String(s)}, `${s}×`));
    speed.value = String(params.has('speed') ? Number(params.get('speed')) : 1);
    timeline.setSpeed(Number(speed.value) || 1);
    speed.addEventListener('change', () => timeline.setSpeed(Number(speed.value)));

    const show = (t) => {
        for (const v of views) v.setTime(t);
        slider.value = String(t);
        clock.textContent = `${formatTime(t)} / ${formatTime(timeline.end)}`;
        playButton.textContent = timeline.playing ? 'Pause' : 'Play';
    };
    const seek = (t, {pause = false} = {}) => {
        if (pause) timeline.pause();
        show(timeline.seek(t));
        return timeline.time;
    };
    slider.addEventListener('input', () => seek(Number(slider.value), {pause: true}));
    playButton.addEventListener('click', () => { timeline.toggle(); show(timeline.time); });
    document.addEventListener('keydown', (e) => {
        if (e.target.tagName === 'SELECT' || e.target.tagName === 'INPUT' && e.target.type !== 'range') return;
        if (e.key === ' ') { e.preventDefault(); timeline.toggle(); show(timeline.time); }
        if (e.key === 'ArrowRight') seek(timeline.time + 0.1, {pause: true});
        if (e.key === 'ArrowLeft') seek(timeline.time - 0.1, {pause: true});
    });

    for (const layer of LAYERS) {
        const box = element('input', {type: 'checkbox'});
        box.checked = !hidden.has(layer);
        box.addEventListener('change', () => views.forEach((v) => v.pane.setLayer(layer, box.checked)));
        $('#layers').append(element('label', {}, box, ` ${layer}`));
    }

    window.viewer = {views, timeline, seek, state: () => ({time: timeline.time, playing: timeline.playing,
                                                           panes: views.map((v) => v.state())})};

    await Promise.all(views.map((v) => v.pane.ready));
    for (const v of views) {
        for (const layer of hidden) if (LAYERS.includes(layer)) v.pane.setLayer(layer, false);
        v.pane.frameView(params.has('at') ? Number(params.get('at')) : timeline.start);
        for (const error of v.pane.errors) showError(`${v.entry.name}: ${error}`);
        for (const warning of v.pane.warnings) showWarning(`${v.entry.name}: ${warning}`);
    }
    seek(params.has('at') ? Number(params.get('at')) : timeline.start);
    if (params.get('play') === '1') timeline.play();
    let last = performance.now();
    const frame = (now) => {
        const dt = (now - last) / 1000;
        last = now;
        if (timeline.playing) show(timeline.tick(dt));
        requestAnimationFrame(frame);
    };
    requestAnimationFrame(frame);
    document.body.dataset.ready = '1';
}

main().catch((e) => {
    showError(e.message || String(e));
    document.body.dataset.ready = '1';
});
