// End-to-end tests of designed terrain: a link runs three generations of a small gate search
// in the background workers, the search picks a layout, *Verify on fresh trials* runs it and
// the four baselines on trials the search never used, and Learn's step on lenses opens the
// window and searches.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { shots, openLab, canvasData, untilData, buttonAt } from './harness.mjs';

const SMALL = 'gate,target:30,window:20,posts:2,generations:3,population:4,trials:4,fresh:20,seed:1';
// What the same search gives natively, on the desktop's threads or one thread
// (app/src/live/design/tests.rs asserts the same): the page's workers must give it too.
const NATIVE_PICKED = '0.00';
const NATIVE_FRESH = '-5.00 [-15.00, 0.00]';

test('a link runs three generations of a design search in the workers and verifies the layout', async () => {
  const { browser, page, problems } = await openLab(`?view=design&design=${encodeURIComponent(SMALL)}&run`);
  try {
    await untilData(page, 'design-phase', 'v === "searching"', 60_000);
    const begun = Date.now();
    await untilData(page, 'design-phase', 'v === "picked"', 300_000);
    const searched = (Date.now() - begun) / 1000;
    assert.equal(await canvasData(page, 'design-generations'), '3', 'three generations scored');
    const workers = Number(await canvasData(page, 'design-workers'));
    assert.ok(workers >= 1, 'the candidates ran in Web Workers');
    const picked = await canvasData(page, 'design-picked');
    console.log(`3 generations of 5 layouts x 4 trials, and the selection, in ${searched.toFixed(1)} s ` +
      `on ${workers} worker(s); kept a mean scoring ${picked} % on the selection trials`);
    assert.equal(picked, NATIVE_PICKED, 'the workers pick the mean the native search picks');
    const [x, y] = await buttonAt(page, 'design-verify-at');
    await page.mouse.click(x, y);
    await untilData(page, 'design-phase', 'v === "verified"', 300_000);
    const fresh = await canvasData(page, 'design-fresh');
    console.log(`on 20 fresh trials: ${fresh} %, ${await canvasData(page, 'design-verdict')} every baseline`);
    assert.equal(fresh, NATIVE_FRESH, 'the fresh trials score as they do natively');
    assert.ok(['beats', 'does not beat'].includes(await canvasData(page, 'design-verdict')));
    assert.equal(await canvasData(page, 'design-error'), '', 'the search did not stop on an error');
    // The address bar carries the window's settings once the link has settled.
    await page.waitForFunction(() => location.search.includes('design=gate'), null,
      { timeout: 10_000, polling: 200 });
    assert.equal(await canvasData(page, 'message'), '', 'no message for a good link');
    await page.screenshot({ path: `${shots}/design-verified.png` });
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});

test('a bad design link says why, and the window still searches with its defaults', async () => {
  const { browser, page, problems } = await openLab('?view=design&design=lens,posts:99');
  try {
    await untilData(page, 'message', 'v.includes("goal \\"lens\\" is unknown")', 60_000);
    assert.equal(await canvasData(page, 'views-open'), 'design', 'the window is open');
    assert.equal(await canvasData(page, 'design-phase'), '', 'nothing runs unasked');
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});

test('Learn step 11 opens the Design window on a gate, and Search runs its first generation', async () => {
  const { browser, page, problems } = await openLab('?learn=11');
  try {
    await untilData(page, 'learn-step', 'v === "11"', 30_000);
    await untilData(page, 'views-open', 'v === "design"', 10_000);
    await untilData(page, 'design-search-at', 'v !== ""', 10_000);
    const [x, y] = await buttonAt(page, 'design-search-at');
    await page.mouse.click(x, y);
    await untilData(page, 'design-phase', 'v === "searching"', 30_000);
    await untilData(page, 'design-generations', 'Number(v) >= 1', 300_000);
    console.log(`step 11: generation 1's best layout scores ${await canvasData(page, 'design-best')} %`);
    await page.screenshot({ path: `${shots}/learn-step-11-design.png` });
    assert.equal(await canvasData(page, 'message'), '', 'no message');
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});
