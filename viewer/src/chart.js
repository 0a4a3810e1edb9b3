// SPDX-License-Identifier: BSD-3-Clause
// Author: the ompl_replan developers
// The small chart under a scene: the applied speed scaling (0 to 1, left axis) and, when the episode has people, the
// separation from them (m, right axis), with the collision onsets and path switches marked and a cursor at the time
// shown. A click seeks.

const FONT = '11px system-ui, sans-serif';
export const CHART_COLOURS = {scaling: '#1f77b4', separation: '#f28e2b', collision: '#e0242b', switch: '#2ca02c',
                              cursor: '#222', axis: '#888', text: '#444'};

export class Chart {
    constructor(canvas, replay, [start, end], onSeek) {
        this.canvas = canvas;
        this.replay = replay;
        this.start = start;
        this.end = end > start ? end : start + 1;
        this.time = start;
        this.maxSeparation = Math.max(0.5, ...replay.separation.map((s) => s.d).filter(Number.isFinite));
        canvas.addEventListener('click', (e) => {
            const r = canvas.getBoundingClientRect();
            onSeek(this.timeAtX(e.clientX - r.left));
        });
    }

    get margins() {
        return {left: 34, right: this.replay.separation.length ? 40 : 10, top: 14, bottom: 18};
    }

    x(t) {
        const m = this.margins;
        return m.left + (t - this.start) / (this.end - this.start) * (this.canvas.width - m.left - m.right);
    }

    timeAtX(px) {
        const m = this.margins;
        return this.start + (px - m.left) / (this.canvas.width - m.left - m.right) * (this.end - this.start);
    }

    setTime(t) {
        this.time = t;
        this.draw();
    }

    draw() {
        const c = this.canvas.getContext('2d');
        const {width, height} = this.canvas;
        const m = this.margins;
        const y0 = height - m.bottom;
        const h = y0 - m.top;
        c.clearRect(0, 0, width, height);
        c.font = FONT;
        c.strokeStyle = CHART_COLOURS.axis;
        c.lineWidth = 1;
        c.beginPath();
        c.moveTo(m.left, m.top);
        c.lineTo(m.left, y0);
        c.lineTo(width - m.right, y0);
        c.stroke();
        c.fillStyle = CHART_COLOURS.text;
        c.textAlign = 'right';
        c.fillText('1', m.left - 4, m.top + 4);
        c.fillText('0', m.left - 4, y0);
        c.textAlign = 'left';
        c.fillStyle = CHART_COLOURS.scaling;
        c.fillText('speed scaling', m.left + 4, m.top - 3);
        for (const e of this.replay.events) {
            if (e.type !== 'PATH_SWITCHED') continue;
            c.strokeStyle = CHART_COLOURS.switch;
            c.beginPath();
            c.moveTo(this.x(e.t), m.top);
            c.lineTo(this.x(e.t), y0);
            c.stroke();
        }
        for (const col of this.replay.collisions) {
            c.fillStyle = CHART_COLOURS.collision;
            c.fillRect(this.x(col.t) - 1.5, m.top, 3, h);
        }
        const plot = (points, value, max, colour) => {
            c.strokeStyle = colour;
            c.lineWidth = 1.5;
            c.beginPath();
            let started = false;
            for (const p of points) {
                const v = value(p);
                if (!Number.isFinite(v)) {
                    started = false;
                    continue;
                }
                const y = y0 - Math.min(1, Math.max(0, v / max)) * h;
                if (started) c.lineTo(this.x(p.t), y);
                else c.moveTo(this.x(p.t), y);
                started = true;
            }
            c.stroke();
        };
        plot(this.replay.frames, (f) => f.scaling, 1, CHART_COLOURS.scaling);
        if (this.replay.separation.length) {
            plot(this.replay.separation, (s) => s.d, this.maxSeparation, CHART_COLOURS.separation);
            c.fillStyle = CHART_COLOURS.separation;
            c.textAlign = 'left';
            c.fillText(`${this.maxSeparation.toFixed(1)} m`, width - m.right + 3, m.top + 4);
            c.fillText('0 m', width - m.right + 3, y0);
            c.textAlign = 'right';
            c.fillText('separation', width - m.right - 4, m.top - 3);
        }
        c.fillStyle = CHART_COLOURS.text;
        c.textAlign = 'left';
        c.fillText(`${this.start.toFixed(1)} s`, m.left, height - 4);
        c.textAlign = 'right';
        c.fillText(`${this.end.toFixed(1)} s`, width - m.right, height - 4);
        c.strokeStyle = CHART_COLOURS.cursor;
        c.lineWidth = 1;
        c.beginPath();
        c.moveTo(this.x(this.time), m.top - 2);
        c.lineTo(this.x(this.time), y0);
        c.stroke();
    }
}
