// End-to-end tests of robots meeting robots: the Robots window runs a pair live and meets,
// switches to a crowd of twenty on a periodic floor, links run a pair ensemble, a pair of two
// bodies and an overtaking in the workers to the command line's fingerprints, a link runs a
// crowd of two bodies live, and Learn's step on robots opens the window.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { shots, openLab, canvasData, untilData, buttonAt } from './harness.mjs';

test('the Robots window runs a pair that meets, then a crowd of twenty, live', async () => {
  const { browser, page, problems } = await openLab('?view=robots');
  try {
    await untilData(page, 'robots', 'v === "2"', 60_000);
    assert.equal(await canvasData(page, 'robots-error'), '', 'no error');
    // A pair at 90 degrees: the robots meet within their first trial (some 30 s simulated).
    await untilData(page, 'robots-contact-steps', 'Number(v) > 0', 120_000);
    const pairTime = Number(await canvasData(page, 'robots-time'));
    console.log(`the pair touched by ${pairTime} s simulated`);
    await page.waitForTimeout(2000);
    await page.screenshot({ path: `${shots}/robots-pair.png` });
    const [x, y] = await buttonAt(page, 'robots-crowd-at');
    await page.mouse.click(x, y);
    await untilData(page, 'robots', 'v === "20"', 60_000);
    const begun = Date.now();
    await untilData(page, 'robots-time', 'Number(v) >= 10', 120_000);
    const wall = (Date.now() - begun) / 1000;
    console.log(`a crowd of 20: 10 s simulated in ${wall.toFixed(1)} s of wall time on the page's thread`);
    await untilData(page, 'robots-contact-steps', 'Number(v) > 0', 120_000);
    await page.screenshot({ path: `${shots}/robots-crowd.png` });
    assert.equal(await canvasData(page, 'robots-error'), '', 'no error');
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});

test('a link to a pair ensemble at 90° runs it in the workers with the native fingerprint', async () => {
  const config = encodeURIComponent(JSON.stringify({ trials: 20, seed: 3 }));
  const { browser, page, problems } = await openLab(`?config=${config}&view=robots&robots=pair:90&run`);
  try {
    await untilData(page, 'pair-fingerprint', 'v && v.length === 16', 240_000);
    assert.equal(await canvasData(page, 'pair-done'), '20');
    assert.equal(await canvasData(page, 'pair-failed'), '0', 'no trial failed');
    assert.equal(await canvasData(page, 'pair-beta'), '90.0');
    const met = Number(await canvasData(page, 'pair-met'));
    const workers = Number(await canvasData(page, 'workers'));
    console.log(`20 pair trials at 90 degrees in ${workers} worker(s); ${met} met`);
    assert.ok(workers >= 1, 'the pair trials ran in Web Workers');
    assert.ok(met >= 10, 'most pairs at 90 degrees meet');
    assert.equal(await canvasData(page, 'pair-fingerprint'), process.env.PAIR_FINGERPRINT,
      'the workers give the same pair records as scatter pair');
    // The address bar carries the window's settings once the link has settled.
    await page.waitForFunction(() => location.search.includes('robots=pair:90'), null,
      { timeout: 10_000, polling: 200 });
    assert.equal(await canvasData(page, 'message'), '', 'no message for a good link');
    await page.screenshot({ path: `${shots}/robots-pair-ensemble.png` });
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});

test('a link to a pair of two bodies runs its ensemble in the workers with the native fingerprint', async () => {
  const config = encodeURIComponent(JSON.stringify({ trials: 4, seed: 2 }));
  const { browser, page, problems } = await openLab(`?config=${config}&view=robots&robots=pair:90:9&run`);
  try {
    await untilData(page, 'pair-fingerprint', 'v && v.length === 16', 240_000);
    assert.equal(await canvasData(page, 'pair-done'), '4');
    assert.equal(await canvasData(page, 'pair-failed'), '0', 'no trial failed');
    assert.ok(Number(await canvasData(page, 'workers')) >= 1, 'the pair trials ran in Web Workers');
    assert.equal(await canvasData(page, 'pair-fingerprint'), process.env.BODIES_FINGERPRINT,
      'the workers give the same records as scatter pair --beta 90 --other-segments 9');
    await page.waitForFunction(() => location.search.includes('robots=pair:90:9'), null,
      { timeout: 10_000, polling: 200 });
    assert.equal(await canvasData(page, 'message'), '', 'no message for a good link');
    await page.screenshot({ path: `${shots}/robots-two-bodies.png` });
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});

test('a link to a crowd of two bodies runs it live, half of each', async () => {
  const { browser, page, problems } = await openLab('?view=robots&robots=crowd:20:4:9');
  try {
    await untilData(page, 'robots', 'v === "20"', 60_000);
    assert.equal(await canvasData(page, 'robots-error'), '', 'no error');
    assert.equal(await canvasData(page, 'robots-bodies'), '13:10,9:10',
      'ten robots of the lab\'s thirteen segments, ten of nine');
    await untilData(page, 'robots-time', 'Number(v) >= 5', 120_000);
    await untilData(page, 'robots-contact-steps', 'Number(v) > 0', 120_000);
    await page.waitForFunction(() => location.search.includes('robots=crowd:20:4:9'), null,
      { timeout: 10_000, polling: 200 });
    assert.equal(await canvasData(page, 'message'), '', 'no message for a good link');
    await page.screenshot({ path: `${shots}/robots-crowd-bodies.png` });
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});

test('a link to an overtaking pair runs its ensemble in the workers with the native fingerprint', async () => {
  const config = encodeURIComponent(JSON.stringify({ trials: 4, seed: 2 }));
  const { browser, page, problems } = await openLab(`?config=${config}&view=robots&robots=overtake:0.3&run`);
  try {
    await untilData(page, 'pair-fingerprint', 'v && v.length === 16', 240_000);
    assert.equal(await canvasData(page, 'pair-done'), '4');
    assert.equal(await canvasData(page, 'pair-failed'), '0', 'no trial failed');
    assert.equal(await canvasData(page, 'pair-beta'), '0.0', 'one path');
    assert.equal(await canvasData(page, 'pair-fingerprint'), process.env.OVERTAKE_FINGERPRINT,
      'the workers give the same overtaking records as scatter pair --beta 0 --other-frequency 0.3');
    await page.waitForFunction(() => location.search.includes('robots=overtake:0.3'), null,
      { timeout: 10_000, polling: 200 });
    assert.equal(await canvasData(page, 'message'), '', 'no message for a good link');
    // The live pair runs on one path beside the map: robot 1 behind robot 0.
    const robots = await canvasData(page, 'robots');
    assert.equal(robots, '2');
    await page.screenshot({ path: `${shots}/robots-overtaking.png` });
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});

test('Learn step 10 opens the Robots window on a pair', async () => {
  const { browser, page, problems } = await openLab('?learn=10');
  try {
    await untilData(page, 'learn-step', 'v === "10"', 20_000);
    await untilData(page, 'robots', 'v === "2"', 60_000);
    await untilData(page, 'robots-time', 'Number(v) > 2', 60_000);
    await page.screenshot({ path: `${shots}/learn-step-10.png` });
    assert.equal(await canvasData(page, 'message'), '', 'no message');
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});
