// SPDX-License-Identifier: BSD-3-Clause
// Bundles the page into dist/ (viewer.js, index.html, style.css): static files, nothing loaded from the network.
import {build} from 'esbuild';
import {copyFileSync, mkdirSync} from 'node:fs';
import {dirname, join} from 'node:path';
import {fileURLToPath} from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const out = join(here, 'dist');
mkdirSync(out, {recursive: true});
await build({
    entryPoints: [join(here, 'src', 'main.js')],
    bundle: true,
    minify: true,
    sourcemap: true,
    format: 'iife',
    target: ['chrome100', 'firefox100', 'safari15'],
    outfile: join(out, 'viewer.js'),
    logLevel: 'warning',
});
for (const f of ['index.html', 'style.css']) copyFileSync(join(here, f), join(out, f));
console.log(`viewer built in ${out}`);
