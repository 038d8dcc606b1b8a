// Bundles src/report.js (three.js, its OrbitControls and STLLoader, uPlot) into one classic
// script and one style sheet: node build.mjs OUT_DIR. Run by the CMake target report-assets.
import { build } from 'esbuild';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const out = process.argv[2];
if (!out) { console.error('usage: node build.mjs OUT_DIR'); process.exit(2); }
await build({
  entryPoints: [path.join(here, 'src/report.js')],
  bundle: true, format: 'iife', minify: process.env.FF_REPORT_DEBUG ? false : true, target: 'es2020', legalComments: 'eof',
  outfile: path.join(out, 'fingerforge-report.js'), logLevel: 'warning',
});
