// The web viewer in a real browser (issue 8): Debian's Chromium, headless, driven by
// playwright-core from web/node_modules. It starts `touchtrack track --input sim://… --serve
// 127.0.0.1:0`, waits for the model, clicks three floor points and checks the plane is set,
// clicks Track and checks the pose read-out follows the frames at ≥ 15 updates a second
// (or, when the tracker itself is slower, every snapshot it published),
// then serves eval results made here with the CLI (`touchtrack view`) and checks the plots
// hold data. Page errors and console errors fail it; screenshots go to --out.
// Exit 0 pass, 1 fail, 77 skipped (no Chromium or no web/node_modules).
import { spawn, spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, rmSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';

const CHROMIUM = '/usr/bin/chromium';
const args = Object.fromEntries(process.argv.slice(2).reduce((pairs, a, i, all) => (a.startsWith('--') ? [...pairs, [a.slice(2), all[i + 1]]] : pairs), []));
const touchtrack = args.touchtrack, webDir = args.web, out = args.out;
if (!touchtrack || !webDir || !out) { console.error('usage: viewer.test.mjs --touchtrack BIN --web DIR --out DIR'); process.exit(1); }
if (!existsSync(CHROMIUM)) { console.log(`SKIP: ${CHROMIUM} is not installed (apt-get install chromium)`); process.exit(77); }
if (!existsSync(path.join(webDir, 'node_modules/playwright-core')) || !existsSync(path.join(webDir, 'node_modules/three'))) {
  console.log(`SKIP: ${webDir}/node_modules lacks playwright-core or three (cd web && npm ci)`);
  process.exit(77);
}
const { chromium } = createRequire(path.join(webDir, 'package.json'))('playwright-core');

rmSync(out, { recursive: true, force: true });
mkdirSync(out, { recursive: true });
const children = [];
const failures = [];
const log = (...m) => console.log('[viewer.test]', ...m);
function check(ok, what) { if (!ok) failures.push(what); log(ok ? 'ok  ' : 'FAIL', what); return ok; }
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// Starts touchtrack and resolves with the viewer's URL from its "viewer at" line.
function startServer(argv, name) {
  return new Promise((resolve, reject) => {
    const child = spawn(touchtrack, argv, { stdio: ['ignore', 'ignore', 'pipe'], env: { ...process.env, TOUCHTRACK_WEB_DIR: webDir } });
    children.push(child);
    let err = '';
    const timer = setTimeout(() => reject(new Error(`${name}: no "viewer at" line within 120 s; stderr: ${err}`)), 120000);
    child.stderr.on('data', (d) => {
      err += d.toString();
      const m = err.match(/viewer at (http:\/\/127\.0\.0\.1:\d+\/)/);
      if (m) { clearTimeout(timer); resolve({ child, url: m[1], stderr: () => err }); }
    });
    child.on('exit', (code) => { clearTimeout(timer); reject(new Error(`${name} exited (${code}) before serving: ${err}`)); });
  });
}

function stopServer(child, timeoutMs = 15000) {
  return new Promise((resolve) => {
    if (child.exitCode !== null) { resolve(child.exitCode); return; }
    const timer = setTimeout(() => { child.kill('SIGKILL'); }, timeoutMs);
    child.once('exit', (code) => { clearTimeout(timer); resolve(code); });
    child.kill('SIGINT');
  });
}

function run(argv, what) {
  const r = spawnSync(touchtrack, argv, { encoding: 'utf8', timeout: 120000 });
  if (r.status !== 0) throw new Error(`${what}: touchtrack ${argv.join(' ')} failed (${r.status}): ${r.stderr}`);
  return r;
}

async function waitFor(page, fn, arg, what, timeoutMs) {
  try {
    await page.waitForFunction(fn, arg, { timeout: timeoutMs, polling: 100 });
    return check(true, what);
  } catch (e) {
    return check(false, `${what} (within ${timeoutMs / 1000} s)`);
  }
}

let browser;
async function main() {
  // A fresh profile (--user-data-dir, which playwright takes as launchPersistentContext's first argument).
  const context = await chromium.launchPersistentContext(path.join(out, 'chromium-profile'), {
    executablePath: CHROMIUM,
    headless: true,
    viewport: { width: 1280, height: 720 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
           '--disable-component-update', '--disable-sync'],
  });
  browser = context;
  const page = await context.newPage();
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(`page error: ${e.message}`));
  page.on('console', (m) => { if (m.type() === 'error') pageErrors.push(`console error: ${m.text()}`); });
  // The stream is aborted when the test navigates away before stopping a server: not an error.
  page.on('requestfailed', (r) => { if (r.failure()?.errorText !== 'net::ERR_ABORTED') pageErrors.push(`request failed: ${r.url()} (${r.failure()?.errorText})`); });
  // Loopback only: anything else is refused (nothing is fetched from the network).
  await context.route((url) => !/^http:\/\/127\.0\.0\.1:\d+\//.test(url.href), (route) => { pageErrors.push(`off-host request: ${route.request().url()}`); route.abort(); });

  // --- live: sim:// track-study, served ---
  const live = await startServer(['track', '--model', 'mug', '--input', 'sim://track-study', '--serve', '127.0.0.1:0',
                                  '--out', path.join(out, 'live.jsonl'), '--sim-set', 'sim.track_study.n_orientations=1',
                                  'sim.track_study.max_angular_speed_rad_s=0.12',
                                  // the costliest sensor effects off: the simulated camera keeps its 30 Hz on a busy machine
                                  'sim.kinect.lateral_noise=false', 'sim.kinect.ir_shadow=false', 'sim.kinect.boundary_bleeding=false'],
                                 'track --serve');
  log('live viewer at', live.url);
  await page.goto(live.url, { timeout: 30000 });
  await waitFor(page, () => /triangles/.test(document.getElementById('model-status').textContent), null, 'the model is loaded', 30000);
  await waitFor(page, () => window.touchtrackViewer && window.touchtrackViewer.cloudSize() > 500, null, 'the point cloud is drawn', 30000);
  check((await page.textContent('#state')) === 'waiting for Track', 'the tracker waits for Track');
  await page.screenshot({ path: path.join(out, '1-waiting.png') });

  // Three points on the floor: the cloud points nearest to three spots low in the view.
  const spots = await page.evaluate(() => {
    const v = window.touchtrackViewer;
    const rect = document.querySelector('#view canvas').getBoundingClientRect();
    const targets = [[0.15, 0.93], [0.85, 0.93], [0.5, 0.8]].map(([fx, fy]) => ({ x: rect.left + fx * rect.width, y: rect.top + fy * rect.height }));
    return targets.map((t) => {
      let best = null, bestD = Infinity;
      for (let i = 0; i < v.cloudSize(); ++i) {
        const s = v.screenOf(i);
        const d = (s.x - t.x) ** 2 + (s.y - t.y) ** 2;
        if (d < bestD) { bestD = d; best = s; }
      }
      return best;
    });
  });
  for (const s of spots) await page.mouse.click(s.x, s.y);
  await waitFor(page, () => /^clicked/.test(document.getElementById('plane-status').textContent), null, 'the plane is set from three clicks', 10000);
  check((await page.textContent('#clicks')) === '3 of 3', 'three clicks counted');
  await waitFor(page, () => window.touchtrackViewer.nAbovePlane > 0, null, 'points above the plane are highlighted', 5000);
  await page.screenshot({ path: path.join(out, '2-plane.png') });

  // Track: the pose read-out appears and follows the frames.
  await page.click('#track-button');
  await waitFor(page, () => /t \(mm\)/.test(document.getElementById('pose').textContent), null, 'a pose after Track', 90000);
  const pose1 = await page.textContent('#pose');
  const frame1 = Number(await page.textContent('#frame'));
  // A frame on which the detector runs holds up the stream (seconds under the sanitizers).
  await waitFor(page, (f) => Number(document.getElementById('frame').textContent) > f + 10, frame1,
                `the frames advance from ${frame1}`, 60000);
  const pose2 = await page.textContent('#pose');
  check(pose1 !== pose2 && /t \(mm\)/.test(pose2), 'the pose read-out changes with the frames');
  check(await page.evaluate(() => window.touchtrackViewer.modelVisible), 'the model is drawn at its pose');
  // Updates a second, counted over the seconds the tracker spent tracking (a detection holds
  // up its frame, and so the stream, by design).
  const rates = [];
  const all = [];
  for (let k = 0; k < 10 && rates.length < 5; ++k) {
    const before = await page.textContent('#state');
    await sleep(1000);
    const sample = await page.evaluate(() => window.touchtrackViewer.updatesPerSecond);
    all.push(`${sample} (${before})`);
    if (before === 'tracking' && (await page.textContent('#state')) === 'tracking') rates.push(sample);
  }
  rates.sort((a, b) => a - b);
  const median = rates.length > 0 ? rates[Math.floor(rates.length / 2)] : 0;
  log('updates/s:', all.join(', '), 'fps', await page.textContent('#fps'), 'latency', await page.textContent('#latency'),
      'stream', await page.textContent('#stream-stats'));
  // 15 a second when the tracker runs at full rate. A tracker slower than that (a sanitiser
  // build, a loaded machine: detections of a second hold up its frames) publishes less, and
  // the stream must then have kept up with it: every published snapshot sent, none dropped.
  const trackerFps = Number(await page.textContent('#fps'));
  const streamStats = await page.textContent('#stream-stats');
  const dropped = Number((/(\d+) dropped/.exec(streamStats) || [])[1]);
  check(rates.length >= 3 && (median >= 15 || (trackerFps < 15 && dropped === 0)),
        `≥ 15 updates a second arrive while tracking, or all of a slower tracker's (median ${median} over ${rates.length} s ` +
        `of tracking at ${trackerFps} fps; stream: ${streamStats})`);
  const sizes = await page.evaluate(() => JSON.stringify(window.touchtrackViewer.last).length);
  log('message size (bytes):', sizes);
  await page.screenshot({ path: path.join(out, '3-tracking.png') });
  await page.click('#detect-button');
  await waitFor(page, () => /detect/.test(document.getElementById('message').textContent), null, 'Detect again is accepted', 10000);
  await page.goto('about:blank');  // the page lets go of the stream before the server stops
  check((await stopServer(live.child)) === 0, 'track --serve stops cleanly on Ctrl-C');
  log(live.stderr().split('\n').filter((l) => /viewer:|tracked/.test(l)).join('\n'));

  // --- results: eval JSON made with the CLI, served by view ---
  const seq = path.join(out, 'seq');
  const results = path.join(out, 'results');
  mkdirSync(results);
  run(['simulate', 'track-study', '--object', 'mug', '-o', seq, '--set', 'sim.track_study.n_orientations=1',
       'sim.track_study.n_directions=1', 'sim.track_study.laps=0.08'], 'simulate');
  const scene = path.join(seq, 'test', '000001');
  const sceneDir = existsSync(scene) ? scene : seq;
  run(['track', '--model', 'mug', '--input', sceneDir, '--init', 'truth', '--out', path.join(out, 'track.jsonl'), '--tum', path.join(out, 'est.txt')], 'track');
  run(['eval', '--estimate', path.join(out, 'est.txt'), '--truth', sceneDir, '--json', path.join(results, 'eval-run1.json'), '--bins', '5'], 'eval');
  const view = await startServer(['view', results, '--serve', '127.0.0.1:0'], 'view');
  await page.goto(view.url, { timeout: 30000 });
  await waitFor(page, () => document.body.dataset.resultsReady === 'true', null, 'the results page is drawn', 20000);
  const plotPoints = await page.evaluate(() => [...document.querySelectorAll('canvas.plot')].map((c) => [c.id, Number(c.dataset.points)]));
  log('plots:', JSON.stringify(plotPoints));
  check(plotPoints.length >= 5, 'the results page has its plots');
  check(plotPoints.find(([id]) => id === 'plot-distance-0')?.[1] > 0, 'error against distance has data');
  check(plotPoints.find(([id]) => id === 'plot-speed-0')?.[1] > 0, 'error against angular speed has data');
  check(plotPoints.find(([id]) => id === 'plot-rotation-runs')?.[1] > 0, 'rotation error per run has data');
  await page.screenshot({ path: path.join(out, '4-results.png'), fullPage: true });
  await page.goto('about:blank');
  check((await stopServer(view.child)) === 0, 'view stops cleanly on Ctrl-C');

  check(pageErrors.length === 0, `no page or console errors${pageErrors.length ? ': ' + pageErrors.join('; ') : ''}`);
}

const deadline = setTimeout(() => { failures.push('the whole test took over 200 s'); finish(); }, 200000);
async function finish() {
  clearTimeout(deadline);
  for (const c of children) if (c.exitCode === null) c.kill('SIGKILL');
  if (browser) await browser.close().catch(() => {});
  writeFileSync(path.join(out, 'result.txt'), failures.length ? failures.join('\n') + '\n' : 'pass\n');
  log(failures.length ? `${failures.length} failed` : 'all passed', `(artefacts in ${out})`);
  process.exit(failures.length ? 1 : 0);
}
main().catch((e) => { failures.push(String(e && e.stack || e)); }).finally(finish);
