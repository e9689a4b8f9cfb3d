// End-to-end tests of the lab as a classroom meets it: four screen sizes in both themes, the
// first live run's collision, the phone layout by touch, the keyboard path to *Run ensemble*,
// and a reload with no network once the page has been visited.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createServer } from 'node:http';
import { readFile } from 'node:fs/promises';
import { extname, join, normalize } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { shots, ARGS, openLab, openPage, canvasData, untilData, pointOf } from './harness.mjs';

const SIZES = [
  { name: 'phone', width: 390, height: 844, touch: true },
  { name: 'tablet', width: 768, height: 1024, touch: true },
  { name: 'laptop', width: 1280, height: 800, touch: false },
  { name: 'projector', width: 1920, height: 1080, touch: false },
];

const screen = ({ width, height, touch }, colorScheme) => ({
  viewport: { width, height }, hasTouch: touch, isMobile: touch, colorScheme,
});

test('at four sizes and in both themes the robot and the run button are in view', async () => {
  for (const size of SIZES) {
    // One browser per size, and a first visit in each theme (a page with storage of its own).
    const first = await openLab('', screen(size, 'light'));
    try {
      for (const theme of ['light', 'dark']) {
        const visit = theme === 'light' ? first : await openPage(first.browser, '', screen(size, theme));
        // A moment for the layout to settle.
        await visit.page.waitForTimeout(500);
        await inView(visit.page, size, theme);
        assert.deepEqual(visit.problems, []);
        // Closed, so that the next visit has the machine to itself.
        await visit.page.context().close();
      }
    } finally {
      await first.browser.close();
    }
  }
});

/// The checks of a first load at `size` in `theme`: the layout, the robot and the run button.
async function inView(page, size, theme) {
  const shot = `${shots}/size-${size.name}-${theme}.png`;
  await page.screenshot({ path: shot });
  const layout = await canvasData(page, 'layout');
  console.log(`${size.width} x ${size.height} ${theme}, t = ${await canvasData(page, 'sim-time')} s: ${layout} layout, head at ${await canvasData(page, 'head-at')}, run at ${await canvasData(page, 'run-at')}`);
  assert.equal(await canvasData(page, 'theme'), theme, `${shot}: the lab follows the system's theme`);
  assert.equal(layout, size.width < 700 ? 'phone' : 'wide', `${shot}: the layout fits the width`);
  assert.equal(await canvasData(page, 'head-visible'), 'true', `${shot}: the robot is in view, under no window`);
  assert.equal(await canvasData(page, 'run-visible'), 'true', `${shot}: the run button is in view`);
  const run = pointOf(await canvasData(page, 'run-at'));
  assert.ok(run.x > 0 && run.x < size.width && run.y > 0 && run.y < size.height, `${shot}: the run button is on the screen`);
}

test('the first live run shows a head-post collision that lasts, with its timer', async () => {
  const { browser, page, problems } = await openLab();
  try {
    await untilData(page, 'head-contact', 'v !== null && v !== ""', 60_000);
    await page.screenshot({ path: `${shots}/first-collision.png` });
    // The contact's length once it has ended, as the lab measured it.
    await untilData(page, 'last-contact', 'v !== null && v !== ""', 60_000);
    const longest = Number(await canvasData(page, 'last-contact'));
    console.log(`the head stayed on the post for ${longest.toFixed(2)} s of simulated time`);
    assert.ok(longest >= 1.0, `the head's contact lasts at least a second (${longest} s)`);
    assert.deepEqual(problems, []);
  } finally {
    await browser.close();
  }
});

test('a link shows the forces on the robot while the head is on the post', async () => {
  const { browser, page, problems } = await openLab('?forces');
  try {
    await untilData(page, 'head-contact', 'Number(v) >= 0.3', 60_000);
    await page.screenshot({ path: `${shots}/forces.png` });
    assert.deepEqual(problems, []);
  } finally {
    await browser.close();
  }
});

test('on a phone, touch opens the controls, pinches the arena and runs an ensemble', async () => {
  const config = encodeURIComponent(JSON.stringify({ trials: 20, seed: 3 }));
  const { browser, page, problems } = await openLab(`?config=${config}`, screen(SIZES[0], 'light'));
  try {
    assert.equal(await canvasData(page, 'layout'), 'phone');
    assert.equal(await canvasData(page, 'sheet-open'), 'false', 'the controls start closed');
    const controls = pointOf(await canvasData(page, 'controls-at'));
    await page.touchscreen.tap(controls.x, controls.y);
    await untilData(page, 'sheet-open', 'v === "true"', 10_000);
    await page.waitForTimeout(500);
    await page.screenshot({ path: `${shots}/phone-controls.png` });
    await page.touchscreen.tap(controls.x, controls.y);
    await untilData(page, 'sheet-open', 'v === "false"', 10_000);

    // Two fingers spread apart over the arena: the camera zooms in.
    const before = Number(await canvasData(page, 'camera-scale'));
    const cdp = await page.context().newCDPSession(page);
    const interventions = [];
    cdp.on('Log.entryAdded', ({ entry }) => {
      if (/passive event listener/.test(entry.text)) interventions.push(entry.text);
    });
    await cdp.send('Log.enable');
    const touches = (d) => [{ x: 195 - d, y: 400, id: 1 }, { x: 195 + d, y: 400, id: 2 }];
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: touches(40) });
    for (let d = 45; d <= 120; d += 5) {
      await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: touches(d) });
      await page.waitForTimeout(20);
    }
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
    await page.waitForTimeout(300);
    const after = Number(await canvasData(page, 'camera-scale'));
    console.log(`pinch: ${before} -> ${after} points per metre`);
    assert.ok(after > 1.3 * before, `a pinch zooms in (${before} -> ${after})`);

    const run = pointOf(await canvasData(page, 'run-at'));
    await page.touchscreen.tap(run.x, run.y);
    // The lab asks for a prediction first: a tap on a guess runs the ensemble.
    await untilData(page, 'asking', 'v === "true"', 10_000);
    await page.waitForTimeout(500);
    await page.screenshot({ path: `${shots}/phone-predict.png` });
    const guess = pointOf(await canvasData(page, 'first-guess-at'));
    await page.touchscreen.tap(guess.x, guess.y);
    await untilData(page, 'trials', 'Number(v) >= 1', 120_000);
    await page.waitForTimeout(1000);
    await page.screenshot({ path: `${shots}/phone-ensemble.png` });
    // Chromium reports a preventDefault in a passive listener as an intervention, in its log
    // rather than the console.
    assert.deepEqual(interventions, [], 'no preventDefault in a passive listener');
    assert.deepEqual(problems, []);
  } finally {
    await browser.close();
  }
});

test('the keyboard alone reaches Run ensemble, makes a prediction and runs it; the answer is in view', async () => {
  const config = encodeURIComponent(JSON.stringify({ trials: 20, seed: 3 }));
  // A 1366 x 768 laptop, where the answer once landed below the fold of the controls.
  const { browser, page, problems } = await openLab(`?config=${config}`, {
    viewport: { width: 1366, height: 768 },
  });
  try {
    await page.waitForTimeout(1000);
    const link = page.url();
    let presses = 0;
    while ((await canvasData(page, 'run-focused')) !== 'true') {
      assert.ok(presses < 80, 'Run ensemble is reached within 80 presses of Tab');
      // One press per frame, and the status read after the frame that took it.
      const frame = Number(await canvasData(page, 'frames'));
      await page.keyboard.press('Tab');
      presses += 1;
      await untilData(page, 'frames', `Number(v) >= ${frame + 2}`, 10_000);
    }
    console.log(`Run ensemble has the focus after ${presses} presses of Tab`);
    await page.screenshot({ path: `${shots}/keyboard-focus.png` });
    // Passing through the sliders' number boxes changed nothing: the link is the same.
    assert.equal(page.url(), link, 'tabbing left the set-up as it was');
    await page.keyboard.press('Enter');
    // The prediction prompt opens with its first guess focused; Enter picks it and runs.
    await untilData(page, 'asking', 'v === "true"', 10_000);
    await page.keyboard.press('Enter');
    await untilData(page, 'trials', 'v === "20"', 180_000);
    await untilData(page, 'prediction', 'v && v.startsWith("You guessed")', 10_000);
    console.log(`beside the guess: ${await canvasData(page, 'prediction')}`);
    await untilData(page, 'prediction-visible', 'v === "true"', 5_000);
    await page.screenshot({ path: `${shots}/prediction.png` });
    assert.deepEqual(problems, []);
  } finally {
    await browser.close();
  }
});

test('with Read aloud on, each control the Tab key reaches is spoken with its value and unit', async () => {
  // The browser's speech, listened in on: what the lab asks it to say.
  const init = () => {
    window.spoken = [];
    speechSynthesis.speak = (utterance) => window.spoken.push(utterance.text);
  };
  const { browser, page, problems } = await openLab('?speak', { init });
  try {
    await page.waitForTimeout(1000);
    // With Read aloud on, egui lets Tab stop on labels too, so the set-up is further on.
    for (let k = 0; k < 40; k += 1) {
      const frame = Number(await canvasData(page, 'frames'));
      await page.keyboard.press('Tab');
      await untilData(page, 'frames', `Number(v) >= ${frame + 2}`, 10_000);
    }
    const spoken = await page.evaluate(() => window.spoken);
    console.log(`spoken: ${spoken.join(' | ')}`);
    assert.ok(spoken.length >= 10, `a control spoken at each press (${spoken.length})`);
    assert.ok(spoken.some((s) => /post radius \(cm\).*2\.25/.test(s)), 'the post radius with its unit and value');
    assert.ok(spoken.some((s) => /f \(Hz\).*0\.15/.test(s)), 'the frequency with its unit and value');
    assert.ok(spoken.includes('ground: wheels: combo box'), 'the ground with what is chosen');
    assert.deepEqual(problems, []);
  } finally {
    await browser.close();
  }
});

// The built page, served by this test so that it can take the server away.
const DIST = fileURLToPath(new URL('../../target/dist/', import.meta.url));
const TYPES = {
  '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm', '.css': 'text/css',
  '.json': 'application/json', '.svg': 'image/svg+xml',
};

function serveDist() {
  const server = createServer(async (request, response) => {
    const path = normalize(decodeURIComponent(new URL(request.url, 'http://x').pathname));
    const file = join(DIST, path.endsWith('/') ? `${path}index.html` : path);
    try {
      const body = await readFile(file);
      response.writeHead(200, { 'content-type': TYPES[extname(file)] ?? 'application/octet-stream' });
      response.end(body);
    } catch {
      response.writeHead(404);
      response.end();
    }
  });
  return new Promise((resolve) => server.listen(0, '127.0.0.1', () => resolve(server)));
}

test('after one visit the lab opens and runs an ensemble with no network', async () => {
  const server = await serveDist();
  const origin = `http://127.0.0.1:${server.address().port}/`;
  const offline = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ARGS });
  try {
    const tab = await offline.newPage({ viewport: { width: 1280, height: 800 } });
    const errors = [];
    tab.on('pageerror', (err) => errors.push(err.message));
    await tab.goto(origin);
    await tab.waitForSelector('#lab_canvas[data-ready="true"]', { timeout: 60_000 });
    // The service worker has installed, keeping the page and its files.
    const kept = await tab.evaluate(async () => {
      await navigator.serviceWorker.ready;
      const cache = await caches.open('active-collisions-lab');
      return (await cache.keys()).map((r) => new URL(r.url).pathname);
    });
    console.log(`kept for offline use: ${kept.join(' ')}`);
    assert.ok(kept.some((p) => p.endsWith('_bg.wasm') && p.startsWith('/web')), 'the page wasm is kept');
    assert.ok(kept.includes('/worker_bg.wasm'), "the worker's wasm is kept");

    await new Promise((resolve) => server.close(resolve));
    server.closeAllConnections();
    const config = encodeURIComponent(JSON.stringify({ trials: 20, seed: 3 }));
    await tab.goto(`${origin}?config=${config}&run`);
    await tab.waitForSelector('#lab_canvas[data-ready="true"]', { timeout: 60_000 });
    await untilData(tab, 'trials', 'v === "20"', 180_000);
    const workers = Number(await canvasData(tab, 'workers'));
    console.log(`offline: 20 trials in ${workers} workers`);
    assert.ok(workers >= 1, 'the workers started from the kept files');
    if (process.env.NATIVE_FINGERPRINT) {
      await untilData(tab, 'fingerprint', 'v && v.length === 16', 30_000);
      assert.equal(await canvasData(tab, 'fingerprint'), process.env.NATIVE_FINGERPRINT);
    }
    await tab.screenshot({ path: `${shots}/offline.png` });
    assert.deepEqual(errors, []);
  } finally {
    await offline.close();
    server.close();
  }
});

test('on a phone at two and three pixels per point the canvas is crisp, and the head on the post shows its label without a panic', async () => {
  for (const scale of [2, 3]) {
    const { browser, page, problems } = await openLab('', {
      screen: { width: 390, height: 844, scale }, hasTouch: true,
    });
    try {
      // The canvas's backing store is its CSS size times the scale: egui draws every pixel.
      const canvas = await page.$eval('#lab_canvas', (c) => ({
        css: [c.clientWidth, c.clientHeight], store: [c.width, c.height], dpr: window.devicePixelRatio,
      }));
      console.log(`scale ${scale}: devicePixelRatio ${canvas.dpr}, canvas ${canvas.css.join(' x ')} CSS px, backing store ${canvas.store.join(' x ')}`);
      assert.equal(canvas.dpr, scale, 'the screen has the scale asked for');
      assert.equal(canvas.css[0], 390, 'the canvas fills the phone');
      for (const k of [0, 1]) {
        assert.ok(Math.abs(canvas.store[k] - canvas.css[k] * scale) <= scale,
          `backing store ${canvas.store[k]} = ${canvas.css[k]} x ${scale}`);
      }
      assert.equal(await canvasData(page, 'layout'), 'phone');
      // The first live run's head reaches the post within seconds; its label is then drawn in
      // an arena narrower than itself.
      // (It fails by timing out: the head never seen on the post, in view, for 0.3 s.)
      await page.waitForFunction(() => {
        const status = document.querySelector('#lab_canvas')?.dataset ?? {};
        return Number(status.headContact || 0) > 0.3 && status.headVisible === 'true';
      }, null, { timeout: 60_000, polling: 100 });
      await page.screenshot({ path: `${shots}/phone-scale-${scale}.png` });
      assert.deepEqual(problems, [], 'no console errors or page errors');
    } finally {
      await browser.close();
    }
  }
});

test('the live robot plays on after an ensemble; Pause, Step and Restart act; a cleared run is not offered back', async () => {
  const config = encodeURIComponent(JSON.stringify({ trials: 20, seed: 3 }));
  const { browser, page, problems } = await openLab(`?config=${config}&run`);
  const time = async () => Number(await canvasData(page, 'sim-time'));
  const press = async (key) => {
    const at = pointOf(await canvasData(page, key));
    await page.mouse.click(at.x, at.y);
    await page.waitForTimeout(400);
  };
  try {
    await untilData(page, 'trials', 'v === "20"', 180_000);
    const t0 = await time();
    await page.waitForTimeout(1500);
    const t1 = await time();
    console.log(`after the ensemble the live run went from t = ${t0} s to ${t1} s`);
    // (It starts again by itself once past the post, so its time may also have fallen.)
    assert.notEqual(t1, t0, `the live robot plays on after the ensemble (${t0} -> ${t1} s)`);
    await page.screenshot({ path: `${shots}/live-after-ensemble.png` });
    await press('pause-at');
    const paused = await time();
    await page.waitForTimeout(800);
    assert.equal(await time(), paused, 'Pause stops the live run');
    // Three steps of 1/120 s: the time shown to 0.01 s moves by at least 0.02 s.
    for (let k = 0; k < 3; k++) await press('step-at');
    assert.ok(await time() > paused, `Step takes a step (${paused} -> ${await time()} s)`);
    await press('restart-at');
    assert.equal(await time(), 0, 'Restart starts the live run again');
    await press('pause-at');
    await page.waitForTimeout(800);
    assert.ok(await time() > 0, 'Play plays it');
    assert.equal(await canvasData(page, 'kept'), '', 'a finished run is not offered back');
    await press('clear-at');
    await page.waitForTimeout(800);
    assert.equal(await canvasData(page, 'kept'), '', 'nor is a cleared one');
    assert.equal(await canvasData(page, 'clear-at'), '', 'the run is cleared');
    assert.deepEqual(problems, []);
  } finally {
    await browser.close();
  }
});

test('on a 1366 x 768 laptop and a phone every window fits the screen', async () => {
  const config = encodeURIComponent(JSON.stringify({ trials: 20, seed: 3 }));
  for (const [name, viewport] of [['laptop', { width: 1366, height: 768 }], ['phone', { width: 390, height: 844 }]]) {
    for (const [what, query, ready] of [
      ['results', `?config=${config}&run&view=results`, ['results-used', 'v === "20"']],
      // The tracked run's window is at its tallest once its 15 sensitivity runs are in.
      ['track', '?track=peg', ['track-sensitivity', 'v === "19"']],
      ['states', `?config=${config}&run&view=states`, ['trials', 'v === "20"']],
      ['inspector', `?config=${config}&run&replay=0`, ['replay', 'v === "0"']],
      ['sweep', `?config=${config}&run&view=sweep&gaps=6,9`, ['sweep-points', 'v === "2"']],
    ]) {
      const { browser, page, problems } = await openLab(query, { viewport });
      try {
        await untilData(page, ready[0], ready[1], 240_000);
        await page.waitForTimeout(500);
        const bottom = Number(await canvasData(page, 'windows-bottom'));
        console.log(`${name} ${what}: the lowest window ends at ${bottom} of ${viewport.height} px`);
        await page.screenshot({ path: `${shots}/fits-${name}-${what}.png` });
        assert.ok(bottom > 0 && bottom <= viewport.height, `${what} ends at ${bottom} px, inside ${viewport.height}`);
        assert.deepEqual(problems, []);
      } finally {
        await browser.close();
      }
    }
  }
});
