// The viewer page: one or two traces side by side on one clock, the controls, the keyboard, the
// URL fragment, and the frame loop.
//
// The traces are embedded in the page (script elements of type application/octet-stream, base64,
// written by `mcswarm view`), so the page needs no server and no network. window.mcswarmViewer
// reports to tests and tools: ready, loadMs (navigation start to the first frame drawn), error,
// the current view (time, selected robot, map mode), and frame statistics.

import { decodeTrace, TICKS_PER_SECOND } from './trace_decoder.js';
import { MapIndex } from './maps.js';
import { COLOURS, MapPainter, drawArena, drawCurves, drawCursor, makeTransform, robotAtPoint } from './render.js';
import { PlaybackClock, SPEEDS, formatFragment, levelAt, metricAt, parseFragment, poseAt, targetAt, tickAt, cellCentre } from './timeline.js';

const FRAME_HISTORY = 600;

function element(tag, attributes = {}, children = []) {
  const e = document.createElement(tag);
  for (const [key, value] of Object.entries(attributes)) {
    if (key === 'text') e.textContent = value;
    else e.setAttribute(key, value);
  }
  for (const child of children) e.append(child);
  return e;
}

/** The bytes of base64 `text` (the browser's own decoder where it has one). */
function fromBase64(text) {
  if (typeof Uint8Array.fromBase64 === 'function') return Uint8Array.fromBase64(text);
  const binary = atob(text);
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
  return bytes;
}

async function embeddedTraces(phases) {
  const scripts = [...document.querySelectorAll('script[type="application/octet-stream"][data-trace]')];
  return Promise.all(
    scripts.map(async (script) => {
      const bytes = fromBase64(script.textContent.trim());
      phases.bytes = performance.now();
      try {
        phases.sections = {};
        return { name: script.dataset.trace, trace: await decodeTrace(bytes, phases.sections) };
      } catch (error) {
        throw new Error(`${script.dataset.trace}: ${error.message}`);
      }
    }),
  );
}

/** One trace's part of the page: its arena canvas, readouts and curves. */
class Pane {
  constructor(index, name, trace, size) {
    this.index = index;
    this.trace = trace;
    this.maps = new MapIndex(trace);
    this.cells = new Uint8Array(trace.grid.size * trace.grid.size);
    this.scratch = new Uint8Array(this.cells.length);
    const ratio = window.devicePixelRatio || 1;
    this.canvas = element('canvas', { class: 'arena', id: `arena-${index}` });
    this.canvas.width = Math.round(size * ratio);
    this.canvas.height = Math.round(size * ratio);
    this.canvas.style.width = `${size}px`;
    this.canvas.style.height = `${size}px`;
    this.transform = makeTransform(trace, this.canvas.width);
    this.canvas.dataset.extent = String(this.transform.extent);
    this.painter = new MapPainter(trace.grid);
    this.curves = element('canvas', { class: 'curves', id: `curves-${index}` });
    this.curves.width = Math.round(size * ratio);
    this.curves.height = Math.round(110 * ratio);
    this.curves.style.width = `${size}px`;
    this.curves.style.height = '110px';
    this.curveImage = new OffscreenCanvas(this.curves.width, this.curves.height);
    drawCurves(this.curveImage.getContext('2d'), trace);
    this.readouts = {
      coverage: element('span', { class: 'value', id: `coverage-${index}` }),
      hi: element('span', { class: 'value', id: `hi-${index}` }),
      selected: element('span', { class: 'value', id: `selected-${index}` }),
    };
    const title = `${name}: policy ${trace.policy}, k ${trace.linkK}, seed ${trace.seed}, ${trace.robotCount} robots, ${trace.endTick / TICKS_PER_SECOND} s`;
    this.root = element('section', { class: 'pane', id: `pane-${index}` }, [
      element('h2', { text: title, title: `recorded by mcswarm ${trace.programVersion}` }),
      this.canvas,
      element('div', { class: 'readouts' }, [
        element('span', { class: 'key', text: 'coverage' }), this.readouts.coverage,
        element('span', { class: 'key swatch-coverage', text: '■' }),
        element('span', { class: 'key', text: 'HI fraction' }), this.readouts.hi,
        element('span', { class: 'key swatch-hi', text: '■' }),
        element('span', { class: 'key', text: 'selected' }), this.readouts.selected,
      ]),
      this.curves,
    ]);
  }

  render(view) {
    const { trace } = this;
    const tick = tickAt(view.time);
    let cells = null;
    if (view.map === 'union') cells = this.maps.unionAt(tick, this.cells, this.scratch);
    else if (view.map === 'robot' && view.robot !== null && view.robot < trace.robotCount) cells = this.maps.mapAt(view.robot, tick, this.cells);
    const ctx = this.canvas.getContext('2d');
    drawArena(ctx, this.painter, { trace, time: view.time, selected: view.robot, cells, showRadio: view.radio, transform: this.transform });
    drawCursor(this.curves.getContext('2d'), this.curveImage, trace, view.time);
    const coverage = metricAt(trace, 'coverage', view.time);
    const hi = metricAt(trace, 'hi_fraction', view.time);
    setValue(this.readouts.coverage, coverage, (v) => v.toFixed(4));
    setValue(this.readouts.hi, hi, (v) => `${(100 * v).toFixed(0)} %`);
    if (view.robot !== null && view.robot < trace.robotCount) {
      const pose = poseAt(trace, view.robot, view.time);
      const target = targetAt(trace, view.robot, tick);
      const t = target >= 0 ? cellCentre(trace.grid, target) : null;
      const level = levelAt(trace, view.robot, tick) ? 'HI' : 'LO';
      this.readouts.selected.textContent =
        `robot ${view.robot} ${level} at (${pose.x.toFixed(2)}, ${pose.y.toFixed(2)}) m` +
        (t ? `, target (${t.x.toFixed(1)}, ${t.y.toFixed(1)}) m` : '');
      this.readouts.selected.dataset.robot = String(view.robot);
    } else {
      this.readouts.selected.textContent = view.map === 'union' ? 'none (map: union of all robots)' : 'none';
      delete this.readouts.selected.dataset.robot;
    }
  }
}

function setValue(span, value, format) {
  span.textContent = value === null ? '-' : format(value);
  span.dataset.value = value === null ? '' : String(value);
}

class Viewer {
  constructor(root, loaded) {
    this.panes = [];
    const end = Math.max(...loaded.map(({ trace }) => trace.endTick)) / TICKS_PER_SECOND;
    this.clock = new PlaybackClock(end);
    this.view = { time: 0, robot: null, map: 'union', radio: true };
    const size = loaded.length > 1 ? 560 : 680;
    this.controls = this.buildControls(end);
    const panes = element('div', { class: 'panes' });
    loaded.forEach(({ name, trace }, i) => {
      const pane = new Pane(i, name, trace, size);
      pane.canvas.addEventListener('click', (event) => this.click(pane, event));
      this.panes.push(pane);
      panes.append(pane.root);
    });
    root.append(this.controls.root, panes, this.legend());
    this.applyFragment(location.hash);
    window.addEventListener('hashchange', () => { this.applyFragment(location.hash); this.dirty = true; });
    document.addEventListener('keydown', (event) => this.key(event));
    this.frameStats = { renderMs: [], intervalMs: [], frames: 0 };
    this.lastFrame = null;
    this.lastFragmentUpdate = 0;
    this.dirty = true;
  }

  buildControls(end) {
    const play = element('button', { id: 'play', type: 'button', text: 'Play', title: 'Play / pause (space)' });
    play.addEventListener('click', () => { this.clock.togglePlay(); this.dirty = true; });
    const speed = element('select', { id: 'speed', title: 'Simulated seconds per second' },
      SPEEDS.map((s) => element('option', { value: String(s), text: `${s}×` })));
    speed.addEventListener('change', () => { this.clock.speed = Number(speed.value); this.dirty = true; });
    const timeline = element('input', { id: 'timeline', type: 'range', min: '0', max: String(end), step: '0.01', value: '0' });
    timeline.addEventListener('input', () => { this.clock.seek(Number(timeline.value)); this.dirty = true; });
    const stepButton = (id, label, ticks, title) => {
      const b = element('button', { id, type: 'button', text: label, title });
      b.addEventListener('click', () => { this.clock.step(ticks); this.dirty = true; });
      return b;
    };
    const map = element('select', { id: 'map', title: 'Map overlay' }, [
      element('option', { value: 'union', text: 'map: union of all robots' }),
      element('option', { value: 'robot', text: "map: selected robot's" }),
      element('option', { value: 'none', text: 'map: none' }),
    ]);
    map.addEventListener('change', () => { this.view.map = map.value; this.dirty = true; });
    const radio = element('input', { id: 'radio', type: 'checkbox', checked: '' });
    radio.addEventListener('change', () => { this.view.radio = radio.checked; this.dirty = true; });
    const time = element('span', { id: 'time', class: 'value' });
    const root = element('div', { class: 'controls' }, [
      play, speed,
      stepButton('back-second', '−1 s', -TICKS_PER_SECOND, 'Back one second (↓ or shift+←)'),
      stepButton('back-tick', '−1 tick', -1, 'Back one tick (←)'),
      stepButton('forward-tick', '+1 tick', 1, 'Forward one tick (→)'),
      stepButton('forward-second', '+1 s', TICKS_PER_SECOND, 'Forward one second (↑ or shift+→)'),
      timeline, time, map,
      element('label', {}, [radio, ' radio']),
    ]);
    return { root, play, speed, timeline, time, map, radio };
  }

  legend() {
    const swatch = (colour, text) => element('span', { class: 'legend-item' }, [element('span', { class: 'swatch', style: `background:${colour}` }), text]);
    return element('div', { class: 'legend' }, [
      swatch('#1f77b4', 'robot in LO'), swatch('#ff7f0e', 'robot in HI'),
      swatch(COLOURS.delivered, 'frame delivered'), swatch(COLOURS.lost, 'frame lost (dashed)'),
      swatch('#3a9d3a', 'Unknown'), swatch('#d62728', 'Frontier'), swatch('#dddddd', 'Free'), swatch('#000000', 'Occupied'),
      element('span', { class: 'legend-item', text: 'keys: space play/pause, ←/→ one tick, ↑/↓ one second; click a robot to see its map' }),
    ]);
  }

  applyFragment(hash) {
    const f = parseFragment(hash);
    if (f.time !== undefined) this.clock.seek(f.time);
    if (f.robot !== undefined) this.view.robot = f.robot;
    if (f.map) this.view.map = f.map;
    else if (f.robot !== undefined) this.view.map = 'robot';
    if (f.speed) this.clock.speed = f.speed;
  }

  click(pane, event) {
    const rect = pane.canvas.getBoundingClientRect();
    const ratio = pane.canvas.width / rect.width;
    const robot = robotAtPoint(pane.trace, pane.transform, this.clock.time, (event.clientX - rect.left) * ratio, (event.clientY - rect.top) * ratio);
    this.view.robot = robot;
    this.view.map = robot === null ? 'union' : 'robot';
    this.dirty = true;
  }

  key(event) {
    if (event.target instanceof HTMLSelectElement) return;
    const second = TICKS_PER_SECOND;
    const moves = { ArrowRight: event.shiftKey ? second : 1, ArrowLeft: event.shiftKey ? -second : -1, ArrowUp: second, ArrowDown: -second };
    if (event.key === ' ') {
      this.clock.togglePlay();
    } else if (event.key in moves) {
      this.clock.step(moves[event.key]);
    } else {
      return;
    }
    event.preventDefault();
    this.dirty = true;
  }

  frame(now) {
    if (this.lastFrame !== null) {
      const interval = now - this.lastFrame;
      this.clock.advance(interval);
      if (this.clock.playing) push(this.frameStats.intervalMs, interval);
    }
    this.lastFrame = now;
    if (this.dirty || this.clock.playing) {
      const start = performance.now();
      this.render();
      push(this.frameStats.renderMs, performance.now() - start);
      ++this.frameStats.frames;
      this.dirty = false;
    }
    requestAnimationFrame((t) => this.frame(t));
  }

  render() {
    this.view.time = this.clock.time;
    for (const pane of this.panes) pane.render(this.view);
    const c = this.controls;
    c.play.textContent = this.clock.playing ? 'Pause' : 'Play';
    c.speed.value = String(this.clock.speed);
    c.timeline.value = String(this.clock.time);
    c.time.textContent = `t = ${this.clock.time.toFixed(2)} s (tick ${tickAt(this.clock.time)})`;
    c.time.dataset.value = String(this.clock.time);
    c.map.value = this.view.map;
    c.radio.checked = this.view.radio;
    const now = performance.now();
    if (!this.clock.playing || now - this.lastFragmentUpdate > 500) {
      history.replaceState(null, '', formatFragment({ time: this.clock.time, robot: this.view.robot, map: this.view.map, speed: this.clock.speed }));
      this.lastFragmentUpdate = now;
    }
  }

  /** Frame statistics while playing: frames drawn, render time and frame interval (ms). */
  stats() {
    const mean = (a) => (a.length ? a.reduce((x, y) => x + y, 0) / a.length : null);
    const p95 = (a) => (a.length ? [...a].sort((x, y) => x - y)[Math.floor(0.95 * (a.length - 1))] : null);
    const interval = mean(this.frameStats.intervalMs);
    return {
      frames: this.frameStats.frames,
      meanRenderMs: mean(this.frameStats.renderMs),
      p95RenderMs: p95(this.frameStats.renderMs),
      meanIntervalMs: interval,
      fps: interval ? 1000 / interval : null,
    };
  }

  resetStats() {
    this.frameStats = { renderMs: [], intervalMs: [], frames: 0 };
  }
}

function push(array, value) {
  array.push(value);
  if (array.length > FRAME_HISTORY) array.shift();
}

async function main() {
  const phases = { script: performance.now() };
  const report = { ready: false, loadMs: null, error: null, phases };
  window.mcswarmViewer = report;
  const root = document.getElementById('viewer');
  try {
    const loaded = await embeddedTraces(phases);
    phases.decoded = performance.now();
    if (loaded.length === 0) throw new Error('the page holds no trace');
    const viewer = new Viewer(root, loaded);
    phases.indexed = performance.now();
    viewer.render();
    report.loadMs = performance.now();
    report.viewer = viewer;
    report.view = () => ({ ...viewer.view, time: viewer.clock.time, playing: viewer.clock.playing, speed: viewer.clock.speed });
    report.stats = () => viewer.stats();
    report.resetStats = () => viewer.resetStats();
    report.ready = true;
    requestAnimationFrame((t) => viewer.frame(t));
  } catch (error) {
    report.error = error.message;
    root.append(element('pre', { class: 'error', text: `This trace cannot be shown: ${error.message}` }));
    console.error(`mcswarm viewer: ${error.message}`);
  }
}

main();
