// SPDX-License-Identifier: BSD-3-Clause
// A small PNG reader for the tests (8-bit RGB or RGBA, not interlaced: what Chromium writes), and pixel counts.
import {inflateSync} from 'node:zlib';

export function decodePng(buffer) {
    const signature = [137, 80, 78, 71, 13, 10, 26, 10];
    if (!signature.every((b, i) => buffer[i] === b)) throw new Error('not a PNG file');
    let offset = 8;
    let width = 0, height = 0, channels = 0;
    const data = [];
    while (offset < buffer.length) {
        const length = buffer.readUInt32BE(offset);
        const type = buffer.toString('ascii', offset + 4, offset + 8);
        const body = buffer.subarray(offset + 8, offset + 8 + length);
        if (type === 'IHDR') {
            width = body.readUInt32BE(0);
            height = body.readUInt32BE(4);
            const [depth, colour, , , interlace] = body.subarray(8, 13);
            if (depth !== 8 || interlace !== 0 || (colour !== 2 && colour !== 6)) {
                throw new Error(`PNG: only 8-bit RGB/RGBA without interlacing (depth ${depth}, colour type ${colour})`);
            }
            channels = colour === 6 ? 4 : 3;
        } else if (type === 'IDAT') {
            data.push(body);
        } else if (type === 'IEND') {
            break;
        }
        offset += 12 + length;
    }
    const raw = inflateSync(Buffer.concat(data));
    const stride = width * channels;
    const pixels = Buffer.alloc(height * stride);
    for (let y = 0; y < height; ++y) {
        const filter = raw[y * (stride + 1)];
        const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
        for (let x = 0; x < stride; ++x) {
            const a = x >= channels ? pixels[y * stride + x - channels] : 0;
            const b = y > 0 ? pixels[(y - 1) * stride + x] : 0;
            const c = x >= channels && y > 0 ? pixels[(y - 1) * stride + x - channels] : 0;
            let v = line[x];
            if (filter === 1) v += a;
            else if (filter === 2) v += b;
            else if (filter === 3) v += (a + b) >> 1;
            else if (filter === 4) {
                const p = a + b - c;
                const pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
                v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
            } else if (filter !== 0) throw new Error(`PNG: bad filter ${filter} on row ${y}`);
            pixels[y * stride + x] = v & 255;
        }
    }
    return {width, height, channels, pixels};
}

/** How many pixels \e test(r, g, b) holds for. */
export function countPixels(image, test) {
    let n = 0;
    for (let i = 0; i < image.pixels.length; i += image.channels) {
        if (test(image.pixels[i], image.pixels[i + 1], image.pixels[i + 2])) ++n;
    }
    return n;
}

/** How many pixels differ between two images of the same size (by more than \e tolerance in some channel). */
export function countDifferent(a, b, tolerance = 8) {
    if (a.width !== b.width || a.height !== b.height) throw new Error('images of different sizes');
    let n = 0;
    for (let i = 0; i < a.pixels.length; i += a.channels) {
        const j = (i / a.channels) * b.channels;
        if (Math.abs(a.pixels[i] - b.pixels[j]) > tolerance || Math.abs(a.pixels[i + 1] - b.pixels[j + 1]) > tolerance ||
            Math.abs(a.pixels[i + 2] - b.pixels[j + 2]) > tolerance) ++n;
    }
    return n;
}
