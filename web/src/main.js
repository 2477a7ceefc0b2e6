// The page: connects to `bsn view`, draws what the display frames say and
// sends the controls' commands. window.bsnView exposes the state the
// browser test and the frame-rate bench read.
import './style.css';
import { Connection } from './connection.js';
import { SceneView } from './scene.js';
import { Plots } from './plots.js';
import { NodeTable } from './table.js';
import { JOINTS, flexionDeg, segmentOf } from './segments.js';

const $ = (id) => document.getElementById(id);
const state = {
  frames: 0,
  fps: 0,
  nodes: new Map(),  // addr -> latest frame node
  stats: null,
  notices: [],
  replies: [],
  rendered: 0,     // scene renders (one per animation frame with new data)
  renderFps: 0,    // renders per second
  dirty: true,
};
window.bsnView = state;

const scene = new SceneView($('scene'));
const plots = new Plots($('euler-plot'), $('joint-plot'), JOINTS.map((j) => j[2]));
const table = new NodeTable($('nodes').tBodies[0]);

function log(text) {
  const el = $('log');
  el.textContent = `${new Date().toISOString().slice(11, 23)} ${text}\n${el.textContent}`.slice(0, 20000);
}

function selectedNode() {
  return $('node-select').value;
}

function plotNode() {
  const selected = selectedNode();
  if (selected !== 'all' && state.nodes.has(selected)) return selected;
  return state.nodes.keys().next().value;
}

function onFrame(frame) {
  state.frames += 1;
  const plotted = plotNode();
  for (const node of frame.nodes) {
    state.nodes.set(node.addr, node);
    if (node.addr === plotted) {
      $('plot-node').textContent = node.label;
      for (const [t, r, p, y] of node.series) plots.euler.push(t, [r, p, y]);
    }
  }
  updateJoints(frame.nodes);
  scene.update(frame.nodes);
  state.dirty = true;
  refreshNodeSelect();
}

// Joint angles from time-aligned samples: nodes send their samples in
// batches at different moments, so the latest orientations of two nodes can
// be a batch (100 ms) apart. Each node's 50 Hz series points (with their
// quaternion) are kept for a few seconds; on the grid of one clock node's
// times, older than JOINT_DELAY_S so every node's batch has arrived, each
// joint takes the samples of its two segments nearest in time (within half
// a 50 Hz period), as the simulator's knee check does.
const HISTORY_S = 3;
const JOINT_DELAY_S = 0.3;
const history = new Map();  // segment -> [{t, q}]
let jointGrid = [];         // clock-node times not yet turned into joint points

function nearest(points, t) {
  let best = null;
  for (let i = points.length - 1; i >= 0; --i) {
    const dt = Math.abs(points[i].t - t);
    if (best === null || dt < Math.abs(best.t - t)) best = points[i];
    if (points[i].t < t - 0.05) break;
  }
  return best && Math.abs(best.t - t) <= 0.011 ? best : null;
}

function updateJoints(nodes) {
  let latest = -Infinity;
  let clock = null;
  for (const node of nodes) {
    const segment = segmentOf(node.label);
    if (!segment || node.series.length === 0) continue;
    const points = history.get(segment) || [];
    if (points.length && node.series[0][0] < points[points.length - 1].t - 1) points.length = 0;  // a seek
    for (const p of node.series) points.push({ t: p[0], q: [p[4], p[5], p[6], p[7]] });
    while (points.length && points[0].t < points[points.length - 1].t - HISTORY_S) points.shift();
    history.set(segment, points);
    latest = Math.max(latest, points[points.length - 1].t);
    if (segment === 'pelvis' || (clock === null && segment.startsWith('thigh'))) clock = node;
  }
  if (clock) for (const p of clock.series) jointGrid.push(p[0]);
  const horizon = latest - JOINT_DELAY_S;
  while (jointGrid.length && jointGrid[0] <= horizon) {
    const t = jointGrid.shift();
    const values = JOINTS.map(([p, d]) => {
      const a = history.has(p) && nearest(history.get(p), t);
      const b = history.has(d) && nearest(history.get(d), t);
      return a && b ? flexionDeg(a.q, b.q) : null;
    });
    if (values.some((v) => v !== null)) plots.joints.push(t, values);
  }
  if (jointGrid.length > 500) jointGrid = jointGrid.slice(-500);
}

function refreshNodeSelect() {
  const select = $('node-select');
  for (const node of state.nodes.values()) {
    let option = [...select.options].find((o) => o.value === node.addr);
    if (!option) {
      option = new Option(node.label, node.addr);
      select.add(option);
    }
    if (option.text !== node.label) option.text = node.label;
  }
}

function onStats(stats) {
  state.stats = stats;
  table.update(stats.nodes);
  $('source').textContent = stats.source.describe + (stats.source.ended ? ` (ended: ${stats.source.end_reason})` : '');
  const rec = stats.recording;
  $('record').textContent = rec.active ? 'Stop recording' : 'Start recording';
  $('record-status').textContent = rec.active ? `recording ${rec.path}: ${rec.records} records` : '';
  for (const id of ['identify', 'calibrate', 'set-rate']) $(id).disabled = !stats.source.can_command;
  if (stats.replay) {
    $('replay').hidden = false;
    const seek = $('seek');
    seek.max = stats.replay.total_seconds;
    if (document.activeElement !== seek) seek.value = stats.replay.seconds;
    $('pause').textContent = stats.replay.paused ? 'Resume' : 'Pause';
    $('position').textContent = `${stats.replay.seconds.toFixed(1)} / ${stats.replay.total_seconds.toFixed(1)} s`;
  }
}

function onNotice(message) {
  state.notices.push(message);
  if (message.type === 'command_response') {
    log(`${message.command} response from ${message.label} (${message.node}): status ${message.status}`);
  } else if (message.type === 'command_ack') {
    log(`coordinator ack of command ${message.sequence}: status ${message.status}`);
  } else if (message.type === 'coordinator_event') {
    log(`coordinator: ${message.event} ${message.node}`);
  } else if (message.type === 'recording') {
    log(message.active ? `recording to ${message.path}` : `recording stopped: ${message.records} records in ${message.path}`);
  } else if (message.type === 'hello') {
    $('source').textContent = message.describe;
  }
}

const wsUrl = `${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`;
const connection = new Connection(wsUrl, {
  onMessage: (message) => {
    if (message.type === 'frame') onFrame(message);
    else if (message.type === 'stats') onStats(message);
    else onNotice(message);
  },
  onState: (open) => {
    $('connection').textContent = open ? 'live' : 'offline';
    $('connection').classList.toggle('live', open);
  },
});

async function command(cmd) {
  try {
    const reply = await connection.send(cmd);
    state.replies.push(reply);
    log(reply.ok ? `${cmd.cmd}: sent${reply.sequence ? ` (sequence ${reply.sequence})` : ''}` : `${cmd.cmd}: ${reply.error}`);
    return reply;
  } catch (error) {
    log(`${cmd.cmd}: ${error.message}`);
    return { ok: false, error: error.message };
  }
}
window.bsnCommand = command;

$('record').onclick = () => command({ cmd: state.stats && state.stats.recording.active ? 'record_stop' : 'record_start' });
$('reference').onclick = () => command({ cmd: 'reference', node: 'all', samples: 100 });
$('identify').onclick = () => command({ cmd: 'identify', node: selectedNode(), value: 5 });
$('calibrate').onclick = () => command({ cmd: 'calibrate', node: selectedNode() });
$('set-rate').onclick = () => command({ cmd: 'rate', node: selectedNode(), value: Number($('rate').value) });
$('pause').onclick = () => command({ cmd: state.stats && state.stats.replay && state.stats.replay.paused ? 'resume' : 'pause' });
$('seek').onchange = () => command({ cmd: 'seek', seconds: Number($('seek').value) });
$('node-select').onchange = () => plots.euler.clear();

// Rendering at the browser's pace, only when a display frame brought new
// data (a 30 Hz stream needs no 60 Hz redraw of the same pose). fps counts
// animation frames, renderFps the renders, both over each second.
let countStart = performance.now();
let counted = 0;
let renderedAtStart = 0;
function animate(now) {
  if (state.dirty) {
    const t0 = performance.now();
    scene.render();
    const t1 = performance.now();
    plots.draw();
    const t2 = performance.now();
    state.sceneMs = 0.9 * (state.sceneMs || 0) + 0.1 * (t1 - t0);
    state.plotMs = 0.9 * (state.plotMs || 0) + 0.1 * (t2 - t1);
    state.rendered += 1;
    state.dirty = false;
  }
  counted += 1;
  state.rafCount = (state.rafCount || 0) + 1;
  if (now - countStart >= 1000) {
    state.fps = (counted * 1000) / (now - countStart);
    state.renderFps = ((state.rendered - renderedAtStart) * 1000) / (now - countStart);
    $('fps').textContent = `${state.renderFps.toFixed(0)} renders/s, ${state.fps.toFixed(0)} fps`;
    countStart = now;
    counted = 0;
    renderedAtStart = state.rendered;
  }
  requestAnimationFrame(animate);
}
requestAnimationFrame(animate);
