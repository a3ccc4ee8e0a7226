// The viewer in a real browser: Debian's Chromium, headless, driven by playwright-core.
//
// It records two 1200 s runs with the built mcswarm (MCSWARM_CLI), writes their viewer pages with
// `mcswarm view`, asks the reference reader (tools/read_trace.py) what the traces hold, and checks
// that the page shows exactly that: no console errors; robot pixels of the right LO/HI colour at
// the recorded positions; after scrubbing to t = 600 s the coverage shown equals the trace's; a
// click on a robot shows its map (cell colours where it differs from the union); play advances
// time; the URL fragment and the keyboard work; two traces side by side share the clock;
// `--png` and `--serve` work. It saves a screenshot and the measured load time and frame rate in
// MCSWARM_ARTIFACTS (default: a temporary directory).
//
// Alone: build mcswarm, run scripts/ensure-viewer-deps.sh, then
//   MCSWARM_CLI=build/release/apps/mcswarm/mcswarm node --test viewer/test/browser
// (or: ctest --preset release -R viewer_browser).
import assert from 'node:assert/strict';
import { execFileSync, spawn } from 'node:child_process';
import { mkdirSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { after, before, test } from 'node:test';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { nextFrames, openBrowser, openViewer } from '../../tools/browser.mjs';

const here = dirname(fileURLToPath(import.meta.url));
const repo = resolve(here, '..', '..', '..');
const cli = process.env.MCSWARM_CLI;
const python = process.env.MCSWARM_PYTHON || '/usr/bin/python3';
const artifacts = process.env.MCSWARM_ARTIFACTS || mkdtempSync(join(tmpdir(), 'mcswarm-viewer-artifacts-'));
const work = mkdtempSync(join(tmpdir(), 'mcswarm-viewer-test-'));
const LO_HI = ['#1f77b4', '#ff7f0e']; // viewer/js/render.js ROBOT_COLOURS
const CELL = ['#3a9d3a', '#d62728', '#dddddd', '#000000']; // Unknown, Frontier, Free, Occupied (sim/map_picture.cpp)

assert.ok(cli, 'set MCSWARM_CLI to the mcswarm program');
mkdirSync(artifacts, { recursive: true });

function mcswarm(...args) {
  return execFileSync(cli, args, { encoding: 'utf8' });
}

function stateAt(trace, seconds) {
  return JSON.parse(execFileSync(python, [join(repo, 'tools', 'read_trace.py'), trace, '--at', String(seconds)], { encoding: 'utf8', maxBuffer: 1 << 26 }));
}

function rgb(hex) {
  const v = parseInt(hex.slice(1), 16);
  return [(v >> 16) & 255, (v >> 8) & 255, v & 255];
}

const traces = { mixed: join(work, 'mixed.trace'), constant: join(work, 'constant.trace') };
const pages = { single: join(work, 'single.html'), pair: join(work, 'pair.html') };
let browser;
const measured = {};

before(() => {
  mcswarm('run', '--policy', 'mc', '--k', '1', '--seed', '3', '-q', '--trace', traces.mixed);
  mcswarm('run', '--policy', 'constant', '--k', '1', '--seed', '3', '-q', '--trace', traces.constant);
  mcswarm('view', traces.mixed, '-o', pages.single);
  mcswarm('view', traces.mixed, traces.constant, '-o', pages.pair);
});

after(async () => {
  if (browser) await browser.close();
  writeFileSync(join(artifacts, 'viewer-measurements.json'), `${JSON.stringify(measured, null, 2)}\n`);
  console.log(`viewer measurements (${join(artifacts, 'viewer-measurements.json')}): ${JSON.stringify(measured)}`);
});

async function open(page, fragment = '') {
  browser ??= await openBrowser();
  const opened = await openViewer(browser.context, pathToFileURL(page).href + fragment);
  assert.deepEqual(opened.problems, [], 'the page must load without errors');
  return opened;
}

/** Canvas geometry of pane `index`: backing size, the data-extent, the element's box. */
async function geometry(page, index = 0) {
  return page.evaluate((i) => {
    const canvas = document.getElementById(`arena-${i}`);
    const box = canvas.getBoundingClientRect();
    return { width: canvas.width, extent: Number(canvas.dataset.extent), left: box.left, top: box.top, cssWidth: box.width };
  }, index);
}

function toPixel(g, x, y) {
  const scale = g.width / (2 * g.extent);
  return [Math.floor((x + g.extent) * scale), Math.floor((g.extent - y) * scale)];
}

async function pixel(page, index, [px, py]) {
  return page.evaluate(({ i, px, py }) => [...document.getElementById(`arena-${i}`).getContext('2d').getImageData(px, py, 1, 1).data].slice(0, 3), { i: index, px, py });
}

async function scrub(page, seconds) {
  await page.evaluate((t) => {
    const timeline = document.getElementById('timeline');
    timeline.value = String(t);
    timeline.dispatchEvent(new Event('input', { bubbles: true }));
  }, seconds);
  await nextFrames(page);
}

/** Robots at least `gap` metres from every other robot and 0.3 m inside the walls. */
function isolatedRobots(state, gap = 0.3) {
  return state.poses.map((p, r) => r).filter((r) => {
    const [x, y] = state.poses[r];
    const far = state.poses.every(([ox, oy], o) => o === r || Math.hypot(ox - x, oy - y) > gap);
    return far && Math.abs(x) < state.half_extent - 0.3 && Math.abs(y) < state.half_extent - 0.3;
  });
}

test('one trace: drawn, scrubbed, clicked, played', async () => {
  const expected = stateAt(traces.mixed, 600);
  const { page } = await open(pages.single, '#t=0');
  const view = () => page.evaluate(() => window.mcswarmViewer.view());

  // Scrub to 600 s: the time and the coverage shown are the trace's.
  await scrub(page, 600);
  assert.equal((await view()).time, 600);
  const coverage = await page.$eval('#coverage-0', (e) => ({ value: e.dataset.value, text: e.textContent }));
  assert.equal(Number(coverage.value), expected.metrics.coverage);
  assert.equal(coverage.text, expected.metrics.coverage.toFixed(4));
  assert.equal(Number(await page.$eval('#hi-0', (e) => e.dataset.value)), expected.metrics.hi_fraction);
  assert.equal(expected.pose_tick, 60000, 'a pose frame at exactly 600 s');

  // The canvas is drawn: not blank, and each isolated robot's centre pixel has its LO/HI colour.
  const g = await geometry(page);
  assert.equal(g.extent, expected.half_extent + 0.1);
  const drawn = await page.evaluate(() => {
    const c = document.getElementById('arena-0');
    const data = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    const colours = new Set();
    let white = 0;
    for (let i = 0; i < data.length; i += 4 * 7) {
      colours.add((data[i] << 16) | (data[i + 1] << 8) | data[i + 2]);
      if (data[i] === 255 && data[i + 1] === 255 && data[i + 2] === 255) ++white;
    }
    return { colours: colours.size, whiteShare: white / (data.length / 28) };
  });
  assert.ok(drawn.colours > 6 && drawn.whiteShare < 0.2, `the canvas looks blank: ${JSON.stringify(drawn)}`);
  const isolated = isolatedRobots(expected);
  assert.ok(isolated.length >= 2, 'the test needs robots apart from the others');
  for (const r of isolated) {
    const [x, y] = expected.poses[r];
    assert.deepEqual(await pixel(page, 0, toPixel(g, x, y)), rgb(LO_HI[expected.levels[r]]), `robot ${r} at (${x}, ${y})`);
  }
  await page.screenshot({ path: join(artifacts, 'viewer-600s.png') });

  // Click a robot: it is selected and its own map is shown: every cell where its map differs from
  // the union (away from robots, their target lines and obstacle outlines) has its map's colour.
  const size = expected.grid.size;
  const centre = (cell) => [(Math.floor(cell / size) - expected.grid.offset) * expected.grid.cell_size,
    ((cell % size) - expected.grid.offset) * expected.grid.cell_size];
  const near = (x, y, d) => expected.poses.some(([px, py]) => Math.hypot(px - x, py - y) < d);
  const nearObstacle = (x, y) => expected.obstacles.some((o) => Math.hypot(o.centre[0] - x, o.centre[1] - y) < (o.kind === 'box' ? Math.hypot(...o.size) / 2 : o.radius) + 0.12);
  const nearTargetLine = (x, y) => expected.targets.some((cell, r) => {
    const [tx, ty] = centre(cell);
    const [px, py] = expected.poses[r];
    const len = Math.hypot(tx - px, ty - py) || 1;
    const u = Math.max(0, Math.min(1, ((x - px) * (tx - px) + (y - py) * (ty - py)) / (len * len)));
    return Math.hypot(px + u * (tx - px) - x, py + u * (ty - py) - y) < 0.1;
  });
  const telling = (r) => [...expected.maps[r]].map((status, cell) => cell).filter((cell) => {
    if (expected.maps[r][cell] === expected.union_map[cell]) return false;
    const [x, y] = centre(cell);
    return Math.abs(x) < 2.8 && Math.abs(y) < 2.8 && !near(x, y, 0.25) && !nearObstacle(x, y) && !nearTargetLine(x, y);
  });
  const robot = isolated.reduce((best, r) => (telling(r).length > telling(best).length ? r : best));
  const cells = telling(robot);
  assert.ok(cells.length >= 5, `robot ${robot}'s map differs from the union in only ${cells.length} cells the test can see`);
  const [rx, ry] = toPixel(g, ...expected.poses[robot]);
  const ratio = g.width / g.cssWidth;
  await page.mouse.click(g.left + (rx + 0.5) / ratio, g.top + (ry + 0.5) / ratio);
  await nextFrames(page);
  assert.equal((await view()).robot, robot);
  assert.equal((await view()).map, 'robot');
  assert.equal(await page.$eval('#selected-0', (e) => e.dataset.robot), String(robot));
  await page.click('#radio'); // radio lines off, so that only the map is under the sampled pixels
  await nextFrames(page);
  for (const cell of cells) {
    assert.deepEqual(await pixel(page, 0, toPixel(g, ...centre(cell))), rgb(CELL[Number(expected.maps[robot][cell])]), `cell ${cell} of robot ${robot}'s map`);
  }
  measured.mapCellsChecked = cells.length;
  await page.click('#radio');

  // Keyboard: arrows step a tick or a second.
  await page.keyboard.press('ArrowRight');
  assert.equal((await view()).time, 600.01);
  await page.keyboard.press('ArrowUp');
  assert.equal((await view()).time, 601.01);
  await page.keyboard.press('ArrowLeft');
  await page.keyboard.press('ArrowDown');
  assert.equal((await view()).time, 600);

  // Play: time advances; at 100x, measure the frame rate and the time a frame takes to draw.
  await page.keyboard.press(' ');
  await page.waitForTimeout(600);
  const playing = await view();
  assert.equal(playing.playing, true);
  assert.ok(playing.time > 600.3, `time advanced to ${playing.time}`);
  await page.selectOption('#speed', '100');
  await page.evaluate(() => window.mcswarmViewer.resetStats());
  const start = (await view()).time;
  await page.waitForTimeout(3000);
  const stats = await page.evaluate(() => window.mcswarmViewer.stats());
  await page.keyboard.press(' ');
  await nextFrames(page);
  const paused = await view();
  assert.equal(paused.playing, false);
  assert.ok(paused.time - start > 150, `at 100x, 3 s of wall time advanced ${paused.time - start} s`);
  measured.playback100x = { ...stats, simulatedSecondsIn3s: paused.time - start };

  // The fragment keeps time, robot, map and speed.
  assert.equal(await page.evaluate(() => location.hash), `#t=${paused.time.toFixed(2)}&robot=${robot}&map=robot&speed=100`);
});

test('the URL fragment opens a view', async () => {
  const { page } = await open(pages.single, '#t=123.45&robot=2');
  const view = await page.evaluate(() => window.mcswarmViewer.view());
  assert.equal(view.time, 123.45);
  assert.equal(view.robot, 2);
  assert.equal(view.map, 'robot');
  assert.match(await page.$eval('#selected-0', (e) => e.textContent), /^robot 2 (LO|HI) at/);
});

test('load time of a 1200 s trace', async () => {
  const times = [];
  for (let i = 0; i < 3; ++i) {
    const { page } = await open(pages.single);
    times.push(await page.evaluate(() => window.mcswarmViewer.loadMs));
    await page.close();
  }
  times.sort((a, b) => a - b);
  measured.loadMs = { runs: times, median: times[1], pageBytes: readFileSync(pages.single).length, traceBytes: readFileSync(traces.mixed).length };
});

test('two traces side by side share the clock', async () => {
  const { page } = await open(pages.pair, '#t=600');
  for (const [i, trace] of [[0, traces.mixed], [1, traces.constant]]) {
    const expected = stateAt(trace, 600);
    assert.equal(Number(await page.$eval(`#coverage-${i}`, (e) => e.dataset.value)), expected.metrics.coverage, `pane ${i}`);
    const g = await geometry(page, i);
    for (const r of isolatedRobots(expected)) {
      assert.deepEqual(await pixel(page, i, toPixel(g, ...expected.poses[r])), rgb(LO_HI[expected.levels[r]]), `pane ${i} robot ${r}`);
    }
  }
  await scrub(page, 300);
  for (const [i, trace] of [[0, traces.mixed], [1, traces.constant]]) {
    assert.equal(Number(await page.$eval(`#coverage-${i}`, (e) => e.dataset.value)), stateAt(trace, 300).metrics.coverage, `pane ${i} at 300 s`);
  }
  await page.screenshot({ path: join(artifacts, 'viewer-pair-300s.png') });
});

test('mcswarm view --png renders a frame', () => {
  const out = join(artifacts, 'frame-600s.png');
  mcswarm('view', traces.mixed, '--png', '600', '--out', out);
  const png = readFileSync(out);
  assert.deepEqual([...png.subarray(0, 8)], [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
  assert.ok(png.readUInt32BE(16) > 600 && png.readUInt32BE(20) > 600, 'a frame of the whole view');
});

test('mcswarm view --serve serves the page on 127.0.0.1 until Ctrl-C', async () => {
  const server = spawn(cli, ['view', traces.mixed, '--serve'], { stdio: ['ignore', 'pipe', 'inherit'] });
  const exited = new Promise((done) => server.on('exit', (code, signal) => done({ code, signal })));
  const url = await new Promise((done, fail) => {
    let out = '';
    server.stdout.on('data', (chunk) => {
      out += chunk;
      const m = /http:\/\/127\.0\.0\.1:(\d+)\//.exec(out);
      if (m) done(m[0]);
    });
    setTimeout(() => fail(new Error(`no address printed: ${out}`)), 10000);
  });
  const response = await fetch(url);
  assert.equal(response.status, 200);
  const body = await response.text();
  assert.equal(body, readFileSync(pages.single, 'utf8'));
  assert.equal((await fetch(`${url}other`)).status, 404);
  server.kill('SIGINT');
  assert.deepEqual(await exited, { code: 0, signal: null });
});
