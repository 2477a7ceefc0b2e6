// End-to-end test of the live view in a real browser (issue 11): a
// lower-body-7 stream served by `bsn view`, the page in Debian's chromium
// driven by playwright-core. Checks: all 7 nodes appear with live figures;
// a node's loss figure on the page equals the host SDK's count for the same
// data (`bsn replay --json` of the same bytes); the 3D canvas is not blank;
// "identify" reaches a node and its response arrives (live source only).
//
// Environment: BSN_CLI (the bsn executable), BSN_WEB (web/ with node_modules
// and dist), BSN_OUT (directory for the recording and screenshot),
// CHROMIUM (default /usr/bin/chromium). Exit 77 = skipped (no chromium).
import { spawn, spawnSync } from 'node:child_process';
import { existsSync, mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';

const cli = process.env.BSN_CLI;
const web = process.env.BSN_WEB;
const out = process.env.BSN_OUT || '/tmp/bsn_view_browser_test';
const chromiumPath = process.env.CHROMIUM || '/usr/bin/chromium';
const started = Date.now();

function fail(message) {
  console.error(`FAIL: ${message}`);
  process.exitCode = 1;
  throw new Error(message);
}
function check(condition, message) {
  if (!condition) fail(message);
  console.log(`ok (${((Date.now() - started) / 1000).toFixed(1)} s): ${message}`);
}

if (!existsSync(chromiumPath)) {
  console.log(`SKIP: ${chromiumPath} is not installed (tools/setup.sh installs Debian's chromium)`);
  process.exit(77);
}
for (const [what, path] of [['bsn CLI (BSN_CLI)', cli], ['playwright-core (run tools/build-web.sh)', join(web || '', 'node_modules/playwright-core/index.mjs')], ['the built page (run tools/build-web.sh)', join(web || '', 'dist/index.html')]]) {
  if (!path || !existsSync(path)) {
    console.error(`FAIL: missing ${what}: ${path}`);
    process.exit(1);
  }
}
const { chromium } = await import(pathToFileURL(join(web, 'node_modules/playwright-core/index.mjs')).href);
mkdirSync(out, { recursive: true });

// The browser first: its start-up can take seconds on a loaded machine and
// must not eat into the live stream.
const browser = await chromium.launch({ executablePath: chromiumPath, headless: true, timeout: 30000,
  args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--use-angle=swiftshader'] });
console.log(`chromium started after ${((Date.now() - started) / 1000).toFixed(1)} s`);

// The source: a real-time simulation when `bsn sim` can serve one, else a
// replay of a simulated recording at the recorded pace.
const simHelp = spawnSync(cli, ['sim', '--help'], { encoding: 'utf8' }).stdout || '';
const live = simHelp.includes('--serve') && simHelp.includes('--realtime') && !process.env.BSN_VIEW_TEST_REPLAY;
const children = [];
process.on('exit', () => { for (const child of children) if (child.exitCode === null) child.kill('SIGTERM'); });
function startChild(args, name) {
  const child = spawn(cli, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  child.output = '';
  child.stdout.on('data', (d) => { child.output += d; });
  child.stderr.on('data', (d) => { child.output += d; });
  child.name = name;
  children.push(child);
  return child;
}
async function waitFor(predicate, timeoutMs, what) {
  const deadline = Date.now() + timeoutMs;
  for (;;) {
    const value = await predicate();
    if (value) return value;
    if (Date.now() > deadline) fail(`timed out after ${timeoutMs} ms waiting for ${what}`);
    await new Promise((r) => setTimeout(r, 100));
  }
}

const seconds = 30;
const recording = join(out, live ? 'live.bsnrec' : 'replayed.bsnrec');
let uri;
if (live) {
  const sim = startChild(['sim', 'lower-body-7', '--seconds', String(seconds), '--realtime', '--serve', 'tcp://127.0.0.1:0'], 'sim');
  const served = await waitFor(() => (sim.output.match(/serving (tcp:\/\/127\.0\.0\.1:\d+)/) || [])[1] || (sim.exitCode !== null && 'exited'), 10000, 'bsn sim to serve');
  if (served === 'exited') fail(`bsn sim --serve exited: ${sim.output}`);
  uri = served;
} else {
  const sim = spawnSync(cli, ['sim', 'lower-body-7', '--seconds', String(seconds), '--record', recording], { encoding: 'utf8' });
  if (sim.status !== 0) fail(`bsn sim failed: ${sim.stderr}`);
  uri = `file:${recording}`;
}
console.log(`source: ${live ? 'real-time simulation' : 'replay of a simulated recording'} (${uri})`);

let view;
let port;
for (let attempt = 0; attempt < 50 && !port; ++attempt) {
  view = startChild(['view', uri, '--listen', '127.0.0.1:0', '--web-root', join(web, 'dist'),
    ...(live ? ['--record', recording] : []), '--seconds', '50'], 'view');
  port = await waitFor(() => {
    const m = view.output.match(/listening on http:\/\/127\.0\.0\.1:(\d+)\//);
    if (m) return Number(m[1]);
    if (view.exitCode !== null) return -1;
    return 0;
  }, 10000, 'bsn view to listen');
  if (port < 0) {
    // A live source not accepting yet: try again.
    port = 0;
    await new Promise((r) => setTimeout(r, 200));
  }
}
check(port > 0, `bsn view listens on port ${port}`);

try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(`http://127.0.0.1:${port}/`);

  // All 7 nodes with live figures: a rate, received samples that grow.
  const rows = async () => page.$$eval('tr[data-testid="node-row"]', (trs) => trs.map((tr) => ({
    label: tr.dataset.label, received: Number(tr.dataset.samplesReceived), lost: Number(tr.dataset.samplesLost),
    rate: Number(tr.cells[2].textContent) })));
  const first = await waitFor(async () => { const r = await rows(); return r.length === 7 && r.every((n) => n.received > 0 && n.rate > 0) && r; }, 25000, 'seven nodes with figures');
  check(true, `7 nodes in the table: ${first.map((n) => n.label).join(', ')}`);
  await waitFor(async () => { const r = await rows(); return r.every((n, i) => n.received > first[i].received); }, 10000, 'the figures to move');
  check(true, 'every node\'s received count grows (live figures)');
  const frames = await page.evaluate(() => window.bsnView.frames);
  check(frames > 10, `the page received ${frames} display frames`);

  // Identify one node and see its response arrive.
  const target = first.find((n) => n.label === 'thigh_l') || first[0];
  const addr = await page.$eval(`tr[data-label="${target.label}"]`, (tr) => tr.dataset.addr);
  await page.selectOption('#node-select', addr, { force: true });
  if (live) {
    await page.click('#identify', { force: true });  // no wait for a still layout: a loaded machine draws slowly
    const response = await waitFor(() => page.evaluate((a) => window.bsnView.notices.find((m) => m.type === 'command_response' && m.node === a && m.command === 'identify'), addr), 15000, 'the identify response');
    check(response.status === 0, `identify response from ${response.label} (${addr}) arrived with status ${response.status}`);
    const log = await page.textContent('#log');
    check(log.includes(`identify response from ${target.label}`), 'the page shows the response in its log');
  } else {
    check(await page.isDisabled('#identify'), 'a replay cannot take node commands: Identify is disabled');
    const reply = await page.evaluate((a) => window.bsnCommand({ cmd: 'identify', node: a }), addr);
    check(!reply.ok && reply.error.includes('cannot take commands'), `the server refuses identify on a replay: ${reply.error}`);
    console.log('NOTE: identify round trip needs `bsn sim --realtime --serve`; not available in this build');
  }

  // The 3D canvas is not blank: pixel variance of its drawing buffer.
  await page.waitForTimeout(300);
  const canvasStats = await page.evaluate(() => {
    const canvas = document.querySelector('#scene canvas');
    const copy = document.createElement('canvas');
    copy.width = canvas.width; copy.height = canvas.height;
    const ctx = copy.getContext('2d');
    ctx.drawImage(canvas, 0, 0);
    const data = ctx.getImageData(0, 0, copy.width, copy.height).data;
    let sum = 0; let sum2 = 0; let n = 0;
    for (let i = 0; i < data.length; i += 16) { const v = (data[i] + data[i + 1] + data[i + 2]) / 3; sum += v; sum2 += v * v; ++n; }
    const mean = sum / n;
    return { width: copy.width, height: copy.height, variance: sum2 / n - mean * mean };
  });
  check(canvasStats.width > 100 && canvasStats.variance > 20, `3D canvas ${canvasStats.width}x${canvasStats.height} is not blank (pixel variance ${canvasStats.variance.toFixed(1)})`);
  await page.screenshot({ path: join(out, 'view.png'), fullPage: true });
  console.log(`screenshot: ${join(out, 'view.png')}`);

  // Loss figure: wait for the end of the stream, then the page's figures of
  // every node must equal the host SDK's count of the same bytes.
  await waitFor(() => page.evaluate(() => window.bsnView.stats && window.bsnView.stats.source.ended), (seconds + 15) * 1000, 'the end of the stream');
  await page.waitForTimeout(600);  // one more stats message after the end
  const final = await rows();
  const replay = spawnSync(cli, ['replay', recording, '--json'], { encoding: 'utf8' });
  if (replay.status !== 0) fail(`bsn replay failed: ${replay.stderr}`);
  const sdk = JSON.parse(replay.stdout);
  for (const node of sdk.nodes) {
    const shown = final.find((n) => n.label === node.label);
    check(shown && shown.received === node.samples_received && shown.lost === node.samples_lost,
      `${node.label}: page shows ${shown && shown.received} received / ${shown && shown.lost} lost, host SDK counts ${node.samples_received} / ${node.samples_lost}`);
  }
  const shownLoss = await page.$eval(`tr[data-label="${target.label}"]`, (tr) => Number(tr.cells[4].textContent));
  const sdkNode = sdk.nodes.find((n) => n.label === target.label);
  check(Math.abs(shownLoss - sdkNode.loss_pct) < 0.001, `${target.label} loss % on the page ${shownLoss} = host SDK ${sdkNode.loss_pct}`);
  check(errors.length === 0, `no page errors${errors.length ? ': ' + errors.join('; ') : ''}`);
} finally {
  await browser.close();
  for (const child of children) if (child.exitCode === null) child.kill('SIGTERM');
}
console.log(`browser test passed in ${((Date.now() - started) / 1000).toFixed(1)} s`);
