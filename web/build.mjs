// Builds the page into dist/: one bundled app.js (three.js, uPlot and the
// page code), its app.css, and index.html. Everything the page loads is in
// dist/, served by `bsn view`; nothing comes from a CDN.
import { build } from 'esbuild';
import { copyFileSync, mkdirSync } from 'node:fs';

mkdirSync('dist', { recursive: true });
await build({
  entryPoints: ['src/main.js'],
  bundle: true,
  minify: true,
  sourcemap: true,
  format: 'esm',
  target: ['es2020'],
  outfile: 'dist/app.js',
  logLevel: 'warning',
});
copyFileSync('index.html', 'dist/index.html');
