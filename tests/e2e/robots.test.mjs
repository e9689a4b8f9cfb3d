// End-to-end tests of robots meeting robots: the Robots window runs a pair live and meets,
// switches to a crowd of twenty on a periodic floor, and Learn's step on robots opens it.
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
