// bench/view page_fps.mjs: the page's frame rate in chromium with 24 nodes.
// Starts `bsn view` on a 24-node replay, opens the page headless, and after
// a warm-up counts for 10 s: animation frames/s (requestAnimationFrame),
// renders/s (frames with new data), display frames received/s, and the
// JS time of one scene render. Prints a table (or --json).
import { spawn } from 'node:child_process';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';

const args = process.argv.slice(2);
const opt = (name) => { const i = args.indexOf(name); return i >= 0 ? args[i + 1] : undefined; };
const cli = opt('--cli');
const web = opt('--web');
const recording = opt('--recording');
const json = args.includes('--json');
const { chromium } = await import(pathToFileURL(join(web, 'node_modules/playwright-core/index.mjs')).href);

const view = spawn(cli, ['view', `file:${recording}`, '--listen', '127.0.0.1:0', '--web-root', join(web, 'dist'), '--seconds', '60'], { stdio: ['ignore', 'pipe', 'inherit'] });
let output = '';
view.stdout.on('data', (d) => { output += d; });
process.on('exit', () => { if (view.exitCode === null) view.kill('SIGTERM'); });
let port = 0;
for (let i = 0; i < 100 && !port; ++i) {
  const m = output.match(/listening on http:\/\/127\.0\.0\.1:(\d+)\//);
  if (m) port = Number(m[1]);
  else await new Promise((r) => setTimeout(r, 100));
}
if (!port) { console.error('view-page: bsn view did not start'); process.exit(1); }

const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, timeout: 30000,
  args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--use-angle=swiftshader'] });
const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
await page.goto(`http://127.0.0.1:${port}/`);
await page.waitForFunction(() => window.bsnView && window.bsnView.nodes.size === 24, null, { timeout: 30000 });
await page.waitForTimeout(3000);
const sample = () => page.evaluate(() => ({ now: performance.now(), frames: window.bsnView.frames, rendered: window.bsnView.rendered, sceneMs: window.bsnView.sceneMs, raf: window.bsnView.rafCount }));
const a = await sample();
await page.waitForTimeout(10000);
const b = await sample();
await browser.close();
view.kill('SIGTERM');
const seconds = (b.now - a.now) / 1000;
const result = {
  bench: 'view-page', nodes: 24, seconds,
  animation_fps: (b.raf - a.raf) / seconds,
  renders_per_s: (b.rendered - a.rendered) / seconds,
  display_frames_per_s: (b.frames - a.frames) / seconds,
  scene_render_ms: b.sceneMs,
};
if (json) {
  console.log(JSON.stringify(result));
} else {
  console.log(`view-page: the page in headless chromium (SwiftShader WebGL), 24 nodes at 100 Hz, 30 Hz display frames, ${seconds.toFixed(1)} s`);
  console.log('  animation frames/s   renders/s   display frames/s   scene render ms');
  console.log(`  ${result.animation_fps.toFixed(1).padStart(18)}   ${result.renders_per_s.toFixed(1).padStart(9)}   ${result.display_frames_per_s.toFixed(1).padStart(16)}   ${result.scene_render_ms.toFixed(1).padStart(15)}`);
}
