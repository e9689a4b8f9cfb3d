// End-to-end test of the built page: load it in headless Chromium, wait for the app's ready
// hook (data-ready="true" on the canvas), check that the simulation runs in the browser with no
// console error and no panic, and save a screenshot.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { chromium } from 'playwright-core';
import { readFileSync } from 'node:fs';
import {
  url, shots, ARGS, openLab, openTab, canvasData, untilData, pointOf, storedTrials, buttonAt,
} from './harness.mjs';

test('the lab starts, simulates and shows no error', async () => {
  const { browser, page, problems, warnings, firstFrameMs } = await openLab();
  try {
    console.log(`first frame after ${firstFrameMs} ms`);
    assert.equal(await page.$('#loading'), null, 'the loading message is removed');
    const t0 = Number(await canvasData(page, 'sim-time'));
    const f0 = Number(await canvasData(page, 'frames'));
    await page.waitForTimeout(3000);
    const t1 = Number(await canvasData(page, 'sim-time'));
    const f1 = Number(await canvasData(page, 'frames'));
    console.log(`in 3 s: ${f1 - f0} frames, ${(t1 - t0).toFixed(2)} s simulated`);
    assert.ok(f1 > f0, 'frames keep coming');
    assert.ok(t1 > t0, 'the simulation advances in the browser');
    assert.equal(await canvasData(page, 'error'), null, 'no start-up error or panic');
    assert.equal(await canvasData(page, 'message'), '', 'no message from the app');
    assert.equal(await page.isVisible('#error'), false, 'no error overlay');
    await page.screenshot({ path: `${shots}/lab.png` });
    assert.deepEqual(problems, [], 'no console errors or page errors');
    assert.deepEqual(warnings, [], 'no console warnings of ours');
  } finally {
    await browser.close();
  }
});

test('a link loads a set-up, runs 20 trials and builds a map', async () => {
  const config = encodeURIComponent(JSON.stringify({ trials: 20, seed: 3 }));
  const { browser, page, problems } = await openLab(`?config=${config}&run`);
  try {
    await page.waitForFunction(
      () => document.querySelector('#lab_canvas')?.getAttribute('data-trials') === '20',
      null,
      { timeout: 180_000, polling: 500 },
    );
    const lit = Number(await canvasData(page, 'map-lit'));
    const workers = Number(await canvasData(page, 'workers'));
    console.log(`20 trials in ${workers} worker(s), ${await canvasData(page, 'worker-ms')} ms each, ${lit} map pixels lit`);
    assert.ok(workers >= 1, 'the trials ran in Web Workers');
    const fingerprint = await canvasData(page, 'fingerprint');
    if (process.env.NATIVE_FINGERPRINT) {
      assert.equal(fingerprint, process.env.NATIVE_FINGERPRINT,
        'the workers give the same records as the native command line');
    }
    assert.ok(lit > 100, 'the probability map is not empty');
    assert.equal(await canvasData(page, 'message'), '', 'no message for a good link');
    await page.screenshot({ path: `${shots}/ensemble.png` });
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});

test('a link to a random field runs the single-post reference, then the field, with its map and spread', async () => {
  const posts = {
    kind: 'random', density: { area_fraction: 0.03 }, radius_min: 0.0225, radius_max: 0.0225,
    min_gap: 0, width: 1.5, depth: 1.0, seed: 1,
  };
  const config = encodeURIComponent(JSON.stringify({ trials: 8, seed: 1, physics: { posts } }));
  const { browser, page, problems } = await openLab(`?config=${config}&run`);
  try {
    await untilData(page, 'trials', 'v === "8"', 300_000);
    assert.equal(await canvasData(page, 'field-reference'), '40', 'the single-post reference ran first');
    assert.ok(Number(await canvasData(page, 'workers')) >= 1, 'in the background workers');
    const outcomes = (await canvasData(page, 'field-outcomes')).split(',').map(Number);
    assert.equal(outcomes.reduce((a, b) => a + b, 0), 8, `every trial has an outcome: ${outcomes}`);
    const predicted = Number(await canvasData(page, 'field-prediction'));
    const simulated = Number(await canvasData(page, 'field-spread-rate'));
    console.log(`field: outcomes ${outcomes}, spread ${simulated} rad^2/m, predicted ${predicted}`);
    assert.ok(predicted > 0, 'the dilute prediction is there');
    assert.ok(Number.isFinite(simulated), 'the spread is fitted');
    assert.ok(Number(await canvasData(page, 'map-lit')) > 1000, 'the field map is not empty');
    assert.equal(await canvasData(page, 'message'), '', 'no message for a good link');
    await page.screenshot({ path: `${shots}/field.png` });
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});

test('a bad link gives a clear message and the lab keeps working', async () => {
  const { browser, page, problems } = await openLab('?config=%7B%22trials%22%3A0%7D&run');
  try {
    const message = await canvasData(page, 'message');
    assert.match(message, /link's set-up was not used: trials must be/);
    const f0 = Number(await canvasData(page, 'frames'));
    await page.waitForTimeout(1500);
    assert.ok(Number(await canvasData(page, 'frames')) > f0, 'still drawing');
    assert.equal(await page.isVisible('#error'), false, 'no error overlay');
    await page.screenshot({ path: `${shots}/bad-link.png` });
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});

test('every refused part of a link is named, in words, and numbers are shown rounded', async () => {
  const radius = encodeURIComponent(JSON.stringify({ physics: { posts: { kind: 'single', radius: 1e308 } } }));
  for (const [query, said] of [
    ['?workers=99999&learn=-3&view=nope&replay=abc&lang=en', [
      'workers must be a whole number from 0 to 16; the link has "99999"',
      'the Learn step must be a whole number from 1 to 11; the link has "-3"',
      'the view "nope" is unknown', 'the replayed trial must be a whole number', 'the key "lang" is unknown',
    ]],
    [`?config=${encodeURIComponent('{"trials": -5}')}`, ['trials must be a whole number, 0 or more; got integer -5']],
    [`?config=${radius}`, ['radius must be 0.001 to 1 m, got 1.000e308']],
  ]) {
    const { browser, page, problems } = await openLab(query);
    try {
      const message = await canvasData(page, 'message');
      console.log(`${query}: ${message}`);
      for (const part of said) assert.ok(message.includes(part), `${part} is in: ${message}`);
      assert.deepEqual(problems, [], 'no console errors or page errors');
    } finally {
      await browser.close();
    }
  }
});

test('a link opens the collision-state view with the particle model beside the trials', async () => {
  const config = encodeURIComponent(JSON.stringify({ trials: 20, seed: 3 }));
  const { browser, page, problems } = await openLab(`?config=${config}&run&view=states`);
  try {
    // Mid-run: the model's dashed path runs ahead of the trial being simulated.
    await page.waitForFunction(
      () => Number(document.querySelector('#lab_canvas')?.getAttribute('data-trials')) >= 3,
      null,
      { timeout: 120_000, polling: 250 },
    );
    await page.screenshot({ path: `${shots}/states-running.png` });
    await page.waitForFunction(
      () => document.querySelector('#lab_canvas')?.getAttribute('data-trials') === '20',
      null,
      { timeout: 180_000, polling: 500 },
    );
    const allowed = Number(await canvasData(page, 'model-allowed'));
    console.log(`model map: ${(allowed * 100).toFixed(1)} % of states allowed`);
    assert.ok(allowed > 0.2 && allowed < 0.8, `a plausible allowed fraction, got ${allowed}`);
    assert.equal(await canvasData(page, 'message'), '', 'no message for a good link');
    await page.screenshot({ path: `${shots}/states.png` });
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});

// The set-up of `scripts/e2e`'s YIELD_FINGERPRINT: a box turned 30° where the post stands, a
// wall behind it to the left and a disc to the right, every one of them tethered (0.2 kg on
// 100 N/m, damping ratio 0.5).
const TETHERED = { mass: 0.2, floor_friction: 0, stiffness: 100, damping: 4.47213595499958 };
const SHAPES = {
  kind: 'obstacles',
  obstacles: [
    { centre: [0, 0], shape: 'rectangle', length: 0.06, width: 0.04, angle: 0.5 },
    { centre: [-0.15, 0.25], shape: 'wall', length: 0.3, thickness: 0.02, angle: 0.2 },
    { centre: [0.14, 0.12], shape: 'disc', radius: 0.0225 },
  ],
};

test('a link with a box, a wall and a tethered post runs its ensemble in the workers with the native fingerprint', async () => {
  const config = encodeURIComponent(JSON.stringify({ trials: 20, seed: 3, physics: { give: TETHERED, posts: SHAPES } }));
  const { browser, page, problems } = await openLab(`?config=${config}&run`);
  try {
    await untilData(page, 'post-give', 'v === "tethered"', 30_000);
    await untilData(page, 'trials', 'v === "20"', 180_000);
    assert.ok(Number(await canvasData(page, 'workers')) >= 1, 'the trials ran in Web Workers');
    if (process.env.YIELD_FINGERPRINT) {
      assert.equal(await canvasData(page, 'fingerprint'), process.env.YIELD_FINGERPRINT,
        'the workers meet the shapes and move them as the command line does');
    }
    assert.equal(await canvasData(page, 'message'), '', 'no message for a good link');
    await page.screenshot({ path: `${shots}/shapes.png` });
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});

test('without workers the lab falls back to its own thread, says so, and gives the same results', async () => {
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ARGS });
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 }, serviceWorkers: 'block' });
  const problems = [];
  page.on('pageerror', (err) => problems.push(`page error: ${err.message}`));
  // The worker's script cannot load: as on a page whose workers are blocked.
  await page.route('**/worker_loader.js', (route) => route.abort());
  try {
    const config = encodeURIComponent(JSON.stringify({ trials: 20, seed: 3 }));
    await page.goto(`${url}?config=${config}&run`);
    await page.waitForFunction(
      () => document.querySelector('#lab_canvas')?.getAttribute('data-trials') === '20',
      null,
      { timeout: 180_000, polling: 500 },
    );
    const notice = await canvasData(page, 'notice');
    console.log(`fallback notice: ${notice}`);
    assert.match(notice, /own thread/, 'a visible notice says where the trials run');
    assert.equal(Number(await canvasData(page, 'workers')), 0, 'no worker ran them');
    if (process.env.NATIVE_FINGERPRINT) {
      assert.equal(await canvasData(page, 'fingerprint'), process.env.NATIVE_FINGERPRINT,
        'the page thread gives the same records too');
    }
    await page.screenshot({ path: `${shots}/fallback.png` });
    assert.deepEqual(problems, [], 'no page errors');
  } finally {
    await browser.close();
  }
});

test('a link replays one trial of the ensemble with the particle model over it', async () => {
  const config = encodeURIComponent(JSON.stringify({ trials: 20, seed: 3 }));
  const { browser, page, problems } = await openLab(`?config=${config}&run&view=states&replay=0`);
  try {
    await page.waitForFunction(
      () => Number(document.querySelector('#lab_canvas')?.getAttribute('data-replay-time')) > 8,
      null,
      { timeout: 180_000, polling: 250 },
    );
    assert.equal(await canvasData(page, 'replay'), '0', 'trial 0 is replayed');
    assert.equal(await canvasData(page, 'message'), '', 'no message for a good link');
    await page.screenshot({ path: `${shots}/replay.png` });
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});

test('a link opens the results view, which counts the finished trials and saves as PNG', async () => {
  const config = encodeURIComponent(JSON.stringify({ trials: 20, seed: 3 }));
  const { browser, page, problems } = await openLab(`?config=${config}&run&view=results`);
  try {
    await page.waitForFunction(
      () => document.querySelector('#lab_canvas')?.getAttribute('data-results-used') === '20',
      null,
      { timeout: 180_000, polling: 250 },
    );
    await page.screenshot({ path: `${shots}/results.png` });
    // "Save as PNG", the window's first button: the window as drawn, downloaded.
    const download = page.waitForEvent('download', { timeout: 30_000 });
    const save = pointOf(await canvasData(page, 'save-results-at'));
    await page.mouse.click(save.x, save.y);
    const saved = await download;
    assert.equal(saved.suggestedFilename(), 'results.png');
    const path = `${shots}/results-saved.png`;
    await saved.saveAs(path);
    const { readFileSync } = await import('node:fs');
    const bytes = readFileSync(path);
    assert.deepEqual([...bytes.subarray(1, 4)], [0x50, 0x4e, 0x47], 'a PNG file');
    // The IHDR's width and height: about the window's 420 points, and taller than wide.
    const [w, h] = [bytes.readUInt32BE(16), bytes.readUInt32BE(20)];
    console.log(`results.png: ${w} x ${h} pixels`);
    assert.ok(w > 300 && w < 600 && h > w, `${w} x ${h}`);
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});

test('a link runs a sweep over two gaps and fits theta_70 = (180/pi) D/d', async () => {
  const config = encodeURIComponent(JSON.stringify({ trials: 20, seed: 5 }));
  const { browser, page, problems } = await openLab(`?config=${config}&view=sweep&run&gaps=4,20`);
  try {
    await page.waitForFunction(
      () => document.querySelector('#lab_canvas')?.getAttribute('data-sweep-points') === '2',
      null,
      { timeout: 300_000, polling: 500 },
    );
    const d = Number(await canvasData(page, 'sweep-d-cm'));
    console.log(`sweep of two gaps: D = ${d} cm`);
    assert.ok(d > 0 && d < 20, `a fitted D in cm (got ${d})`);
    assert.equal(await canvasData(page, 'sweep-running'), 'false', 'the sweep has ended');
    assert.equal(await canvasData(page, 'message'), '', 'no message');
    await page.screenshot({ path: `${shots}/sweep.png` });
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});

test('the address bar follows the set-up, and reopening it gives the same set-up', async () => {
  const config = encodeURIComponent(JSON.stringify({ trials: 30, seed: 11 }));
  const { browser, page, problems } = await openLab(`?config=${config}&view=results&workers=0`);
  try {
    await page.waitForFunction(() => location.search.includes('view=results'), null, { timeout: 20_000 });
    const shown = new URL(page.url());
    assert.ok(!shown.searchParams.has('run'), 'the address does not run on reload');
    assert.equal(shown.searchParams.get('workers'), '0', 'the link\'s workers are kept');
    const kept = JSON.parse(shown.searchParams.get('config'));
    assert.equal(kept.trials, 30);
    assert.equal(kept.seed, 11);
    // Reload from the address bar: the same set-up, no message.
    await page.reload();
    await page.waitForSelector('#lab_canvas[data-ready="true"]', { timeout: 60_000 });
    assert.equal(await canvasData(page, 'message'), '');
    assert.equal(new URL(page.url()).searchParams.get('config'), shown.searchParams.get('config'));
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});

// The browser keeps what it has done: finished trials are kept in localStorage, a reloaded
// run offers them back, and a worker that dies mid-run is replaced. Each check ends on the
// fingerprint of the whole ensemble, which must equal an uninterrupted run's: no trial lost,
// none counted twice.
// Enough trials (some 5 ms each in a worker) that a reload or a lost worker comes mid-run, and
// that a run with one worker lasts over 10 s: the second-tab test must find the first tab still
// running after it has opened and watched 60 trials (1000 left it only ~80 short of the end,
// once trials took up their approach from the free run too; 400 did before that).
const KEPT_TRIALS = 2500;
const KEPT_CONFIG = encodeURIComponent(JSON.stringify({ trials: KEPT_TRIALS, seed: 3 }));

// The fingerprint of the trials run in one go: the command line's if scripts/e2e passes it
// (KEPT_FINGERPRINT), or else a run in a fresh page (whose workers give the command line's
// records: the test of 20 trials above checks that).
let reference = process.env.KEPT_FINGERPRINT;
async function uninterrupted() {
  if (!reference) {
    const { browser, page } = await openLab(`?config=${KEPT_CONFIG}&run`);
    try {
      await untilData(page, 'fingerprint', 'v && v.length === 16', 300_000);
      reference = await canvasData(page, 'fingerprint');
      console.log(`uninterrupted: ${KEPT_TRIALS} trials, ${await canvasData(page, 'worker-ms')} ms each, fingerprint ${reference}`);
    } finally {
      await browser.close();
    }
  }
  return reference;
}

test('a run reloaded half-way offers its kept trials, and resuming ends on the uninterrupted fingerprint', async () => {
  const want = await uninterrupted();
  const { browser, page, problems } = await openLab(`?config=${KEPT_CONFIG}&run`);
  try {
    // Kept trials are written in batches of 16, or each second.
    await untilData(page, 'trials', 'Number(v) >= 40', 180_000);
    const before = Number(await canvasData(page, 'trials'));
    assert.ok(before < KEPT_TRIALS, `the reload comes mid-run (${before} done)`);
    await page.reload();
    await page.waitForSelector('#lab_canvas[data-ready="true"]', { timeout: 60_000 });
    // The address bar lost `run` as the link settled: the lab waits, offering what it kept.
    await untilData(page, 'kept', `/^\\d+\\/${KEPT_TRIALS}$/.test(v ?? '')`, 20_000);
    const [kept] = (await canvasData(page, 'kept')).split('/').map(Number);
    console.log(`reloaded after ${before} trials; ${kept} of ${KEPT_TRIALS} were kept`);
    assert.ok(kept >= 16 && kept < KEPT_TRIALS, `${kept} kept, ${before} done before the reload`);
    assert.equal(await canvasData(page, 'trials'), null, 'nothing runs before the user says');
    await page.screenshot({ path: `${shots}/resume-offer.png` });
    const [x, y] = await buttonAt(page, 'resume-at');
    await page.mouse.click(x, y);
    await untilData(page, 'trials-resumed', `Number(v) === ${kept}`, 20_000);
    assert.ok(Number(await canvasData(page, 'trials')) >= kept, 'the kept trials are in at once');
    assert.equal(await canvasData(page, 'kept'), '', 'the offer is taken');
    await untilData(page, 'trials', `v === '${KEPT_TRIALS}'`, 180_000);
    await untilData(page, 'fingerprint', 'v && v.length === 16', 10_000);
    assert.ok(Number(await canvasData(page, 'workers')) >= 1, 'the missing trials ran in workers');
    assert.equal(await canvasData(page, 'fingerprint'), want,
      'the resumed ensemble is the uninterrupted one');
    await page.screenshot({ path: `${shots}/resumed.png` });
    // Reopened once more, the whole run is kept: Start over drops it and runs it again.
    await page.reload();
    await page.waitForSelector('#lab_canvas[data-ready="true"]', { timeout: 60_000 });
    await untilData(page, 'kept', `v === '${KEPT_TRIALS}/${KEPT_TRIALS}'`, 20_000);
    const [sx, sy] = await buttonAt(page, 'start-over-at');
    await page.mouse.click(sx, sy);
    await untilData(page, 'trials', 'v !== null', 20_000);
    assert.equal(await canvasData(page, 'trials-resumed'), '0', 'started over from nothing');
    assert.equal(await canvasData(page, 'kept'), '', 'nothing offered any more');
    assert.equal(await canvasData(page, 'message'), '', 'no message');
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});

test('a tab sent to the background, then closed, mid-run, loses no finished trial', async () => {
  const { browser, page, problems } = await openLab(`?config=${KEPT_CONFIG}&run`);
  try {
    await untilData(page, 'trials', 'Number(v) >= 30', 180_000);
    // Hidden: everything finished is written at once, before another frame.
    // (The store is counted from the localStorage it stages batches in, read at once, and
    // the IndexedDB they move to.)
    const hidden = await page.evaluate(async (count) => {
      const done = Number(document.querySelector('#lab_canvas').getAttribute('data-trials'));
      Object.defineProperty(document, 'visibilityState', { value: 'hidden', configurable: true });
      document.dispatchEvent(new Event('visibilitychange'));
      const stored = new Function(`return (${count})()`)();
      delete document.visibilityState;
      return { done, stored: (await stored).trials };
    }, storedTrials.toString());
    console.log(`hidden after ${hidden.done} trials: ${hidden.stored} stored at once`);
    assert.ok(hidden.stored >= hidden.done, `hidden, ${hidden.stored} of ${hidden.done} finished trials are stored`);
    // Closed (navigated away): the same, and a reopened tab offers every one of them.
    await untilData(page, 'trials', `Number(v) >= ${hidden.done + 10}`, 180_000);
    const done = Number(await canvasData(page, 'trials'));
    assert.ok(done < KEPT_TRIALS, `the tab closes mid-run (${done} done)`);
    // The address the lab keeps up to date (its set-up, without `run`).
    const address = page.url();
    await page.goto('about:blank');
    await page.goto(address);
    await page.waitForSelector('#lab_canvas[data-ready="true"]', { timeout: 60_000 });
    await untilData(page, 'kept', `/^\\d+\\/${KEPT_TRIALS}$/.test(v ?? '')`, 20_000);
    const [kept] = (await canvasData(page, 'kept')).split('/').map(Number);
    console.log(`closed after ${done} trials; reopened, ${kept} are kept`);
    assert.ok(kept >= done, `${kept} kept of ${done} finished before the tab closed`);
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});

// The trials a tab ran itself: those it shows, less those it took from the store (both read
// at once, between two of its frames).
const ranHere = (page) => page.$eval('#lab_canvas', (c) =>
  Number(c.getAttribute('data-trials')) - Number(c.getAttribute('data-trials-resumed')));

test('a second tab of a running set-up says so, watches, takes over, and the run ends once, on the fingerprint', async () => {
  const want = await uninterrupted();
  // One worker each, so that the first tab is still running when the second takes over.
  const link = `?config=${KEPT_CONFIG}&workers=1&run`;
  const { browser, page: first, problems } = await openLab(link);
  try {
    await untilData(first, 'trials', 'Number(v) >= 20', 180_000);
    const { page: second, problems: secondProblems } = await openTab(first, link);
    await untilData(second, 'elsewhere', "v === 'asked'", 20_000);
    assert.equal(await canvasData(second, 'kept'), '', 'no offer of the other tab\'s trials');
    await second.screenshot({ path: `${shots}/second-tab.png` });
    let [x, y] = await buttonAt(second, 'watch-at');
    await second.mouse.click(x, y);
    await untilData(second, 'elsewhere', "v === 'watching'", 10_000);
    // Watching, it shows the first tab's trials as that tab keeps them, and runs none.
    await untilData(second, 'trials', 'Number(v) >= 60', 180_000);
    const shown = Number(await canvasData(second, 'trials'));
    assert.equal(await ranHere(second), 0, 'every trial shown came from the first tab');
    assert.equal(await canvasData(second, 'workers'), '0', 'no workers of its own run them');
    const before = Number(await canvasData(first, 'trials'));
    assert.ok(before < KEPT_TRIALS - 50, `the first tab is still running (${before} done)`);
    // Taken over, the first tab stops, says so and watches; the second runs the rest.
    [x, y] = await buttonAt(second, 'take-over-at');
    await second.mouse.click(x, y);
    // As long as the first tab may take to hear of it (below): on a loaded machine (CI's
    // e2e stage) 10 s was once not enough.
    await untilData(second, 'elsewhere', "v === ''", 30_000);
    // The first tab, drawing about a frame a second beside the second, hears of it next frame.
    await untilData(first, 'elsewhere', "v === 'watching'", 30_000);
    assert.match(await canvasData(first, 'notice'), /took this run over/);
    assert.equal(await canvasData(first, 'workers'), '0', 'its workers stopped');
    const ranFirst = await ranHere(first);
    await first.screenshot({ path: `${shots}/taken-over.png` });
    await untilData(second, 'trials', `v === '${KEPT_TRIALS}'`, 240_000);
    await untilData(second, 'fingerprint', 'v && v.length === 16', 10_000);
    console.log(`second tab: ${shown} trials watched, ${await ranHere(second)} run itself; ` +
      `the first ran ${ranFirst}`);
    assert.ok(Number(await canvasData(second, 'workers')) >= 1, 'the rest ran in its workers');
    assert.equal(await canvasData(second, 'fingerprint'), want, 'no trial lost, none counted twice');
    // The first tab, watching, ends on the same ensemble, having run nothing more.
    await untilData(first, 'fingerprint', 'v && v.length === 16', 30_000);
    assert.equal(await canvasData(first, 'fingerprint'), want);
    assert.equal(await ranHere(first), ranFirst, 'the first tab ran nothing once taken over');
    for (const page of [first, second]) {
      assert.equal(await canvasData(page, 'elsewhere'), '', 'nothing left to watch');
      assert.equal(await canvasData(page, 'kept'), '', 'no offer over a whole ensemble');
    }
    assert.deepEqual([...problems, ...secondProblems], [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});

// Stops one of the page's workers mid-run by `how` (run in the worker), then checks that it
// is replaced and the ensemble still ends on the uninterrupted fingerprint.
async function loseAWorker(how, expected) {
  const want = await uninterrupted();
  const { browser, page, problems } = await openLab(`?config=${KEPT_CONFIG}&run`);
  try {
    await untilData(page, 'trials', 'Number(v) >= 5', 180_000);
    const workers = page.workers();
    assert.ok(workers.length >= 1, 'the page has workers');
    const lostAt = Date.now();
    // The worker may be gone before it answers.
    await workers[0].evaluate(how).catch(() => {});
    await untilData(page, 'workers-replaced', 'Number(v) >= 1', 180_000);
    const after = ((Date.now() - lostAt) / 1000).toFixed(1);
    console.log(`worker replaced ${after} s after it was lost (${await canvasData(page, 'worker-ms')} ms a trial)`);
    await untilData(page, 'trials', `v === '${KEPT_TRIALS}'`, 240_000);
    await untilData(page, 'fingerprint', 'v && v.length === 16', 10_000);
    assert.equal(await canvasData(page, 'fingerprint'), want, 'no trial lost, none counted twice');
    assert.ok(Number(await canvasData(page, 'workers')) >= 1, 'still in workers, not the page thread');
    assert.equal(await canvasData(page, 'message'), '', 'no message');
    const unexpected = problems.filter((p) => !expected || !p.includes(expected));
    assert.deepEqual(unexpected, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
}

test('a worker closed mid-run (no error event) is caught stalled, replaced, and its trials run again', async () => {
  await loseAWorker(() => self.close());
});

test('a worker that crashes mid-run (an error event) is replaced, and its trials run again', async () => {
  await loseAWorker(() => { setTimeout(() => { throw new Error('a crash for the test'); }, 0); }, 'a crash for the test');
});

test('a link to the bundled peg trial measures it beside its start-matched simulation', async () => {
  const { browser, page, problems } = await openLab('?track=peg');
  try {
    // The study runs on the page's thread: the robot and the simulation at once, then the 19
    // sensitivity runs, one a frame.
    await untilData(page, 'track-sensitivity', 'v === "19"', 240_000);
    const theta = Number(await canvasData(page, 'track-theta'));
    const tau = Number(await canvasData(page, 'track-tau-max'));
    const simTheta = Number(await canvasData(page, 'track-sim-theta'));
    console.log(`peg trial: robot theta ${theta} deg, tau_max ${tau} s; simulation theta ${simTheta} deg`);
    // docs/measurements.md, "A tracked collision: the peg trial": studied with the real
    // robot's own body (its 3.7 cm width decides which segment touches, so tau_max is 1.62 s),
    // the robot's theta lies inside the band of the simulation's 19 starts, and the
    // start-matched run turns as the robot did, 19.0 against 18.75 degrees.
    assert.equal(await canvasData(page, 'track-body'), 'robot', 'the robot\'s own body by default');
    assert.ok(Math.abs(theta - 18.75) < 1, `the robot's theta: ${theta}`);
    assert.ok(Math.abs(tau - 1.62) < 0.05, `the robot's tau_max: ${tau}`);
    const [low, high] = (await canvasData(page, 'track-sim-band')).split(',').map(Number);
    console.log(`the simulation's theta over 19 starts: ${low} to ${high} deg`);
    assert.ok(low <= theta && theta <= high, `the robot's ${theta} in ${low} to ${high}`);
    assert.ok(Math.abs(simTheta - theta) < 1, `the simulation turns as the robot did: ${simTheta}`);
    assert.equal(await canvasData(page, 'track-error'), null, 'the run was studied');
    await page.screenshot({ path: `${shots}/track.png` });
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});

test('tracked-run files: a dropped bad file is refused by line, and picked files are measured', async () => {
  const { browser, page, problems } = await openLab('?view=track');
  try {
    // A marker file cut off mid-row, dropped on the page: refused, naming the file and line.
    const good = readFileSync(new URL('../../data/robot/peg_trial_markers.csv', import.meta.url), 'utf8');
    const truncated = good.slice(0, 2000);
    await page.evaluate((text) => {
      const dt = new DataTransfer();
      dt.items.add(new File([text], 'truncated.csv', { type: 'text/csv' }));
      const canvas = document.querySelector('#lab_canvas');
      for (const type of ['dragenter', 'dragover', 'drop']) {
        canvas.dispatchEvent(new DragEvent(type, { dataTransfer: dt, bubbles: true, cancelable: true, clientX: 700, clientY: 500 }));
      }
    }, truncated);
    await untilData(page, 'track-message', 'v && v.startsWith("error")', 30_000);
    assert.equal(await canvasData(page, 'track-message'), 'error: truncated.csv: line 8: 12 cells, expected 29');
    assert.equal(await canvasData(page, 'track-theta'), null, 'nothing was measured from the bad file');
    // The window's Open files... button (drawn where the status hook says), then the files.
    // Listen first: Playwright takes over the chooser only once its listener is in place.
    const choosing = page.waitForEvent('filechooser', { timeout: 30_000 });
    const button = pointOf(await canvasData(page, 'track-open-files'));
    await page.mouse.move(button.x, button.y);
    await page.waitForTimeout(300);
    await page.mouse.down();
    await page.waitForTimeout(100);
    await page.mouse.up();
    const chooser = await choosing;
    const data = new URL('../../data/robot/', import.meta.url).pathname;
    await chooser.setFiles([`${data}peg_trial_markers.csv`, `${data}peg_trial_post_force.csv`]);
    await untilData(page, 'track-theta', 'v !== null', 120_000);
    assert.ok(Math.abs(Number(await canvasData(page, 'track-theta')) - 18.75) < 1);
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});

test('the Learn step on compliance sets up soft servos, and the joints yield on the post', async () => {
  const { browser, page, problems } = await openLab('?learn=7');
  try {
    await page.waitForFunction(
      () => document.querySelector('#lab_canvas')?.getAttribute('data-engine') === 'compliant',
      null,
      { timeout: 60_000, polling: 250 },
    );
    // Running free (after the start's transient, before the post) the soft joints lag the
    // gait by a few degrees; with the head on the post (from about 7 s), about twice as far.
    const free = [];
    const pressed = [];
    const deadline = Date.now() + 90_000;
    while (Date.now() < deadline && pressed.length < 12) {
      const error = Number(await canvasData(page, 'joint-error-deg'));
      const time = Number(await canvasData(page, 'sim-time'));
      if (time > 2 && time < 5) free.push(error);
      if (time > 7.5 && time < 12) pressed.push(error);
      await page.waitForTimeout(250);
    }
    assert.ok(free.length > 0 && pressed.length > 0, `free ${free}, pressed ${pressed}`);
    const most = (xs) => Math.max(...xs);
    assert.ok(most(free) > 1, `free, the joints lag by ${most(free)} degrees`);
    assert.ok(most(pressed) > 1.5 * most(free), `free ${most(free)}, on the post ${most(pressed)}`);
    await page.screenshot({ path: `${shots}/learn_compliance.png` });
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});
