// Learn, step by step: each step's claim, checked from the status hook on a 1366 x 768
// laptop, and every step turned to with *Next* on a phone at three pixels per point.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openLab, canvasData, pointOf, untilData, shots } from './harness.mjs';

const LAPTOP = { viewport: { width: 1366, height: 768 } };
// theta_70 of `scatter ensemble --trials 300 --seed 1 --post-mass 0.2 --tether-stiffness 100
// --tether-damping 4.47213595499958`, degrees: 1.793 (the fixed post's 300 trials: 4.45).
const STEP_9_THETA_70 = 1.79;
const number = async (page, key) => Number(await canvasData(page, key));
const press = async (page, key) => {
  const at = await canvasData(page, key);
  assert.ok(at, `${key} is drawn`);
  const { x, y } = pointOf(at);
  await page.mouse.click(x, y);
};

/// Opens the lab at Learn step `n` on the laptop, runs `check`, and saves the screenshot.
async function onStep(n, check, path = `?learn=${n}`) {
  const { browser, page, problems } = await openLab(path, LAPTOP);
  try {
    await check(page);
    assert.equal(await canvasData(page, 'message'), '', 'no message');
    await page.screenshot({ path: `${shots}/learn-step-${n}-laptop.png` });
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
}

test('Learn step 1: the head stays on the post, timed, and the robot carries on', async () => {
  await onStep(1, async (page) => {
    // The live run's head contact lasts about 1.9 s (a native test checks the 26° turn).
    await untilData(page, 'last-contact', 'v !== "" && Number(v) > 1.2', 90_000);
    assert.equal(await canvasData(page, 'views-open'), '', 'no window over the arena');
    assert.equal(await canvasData(page, 'head-visible'), 'true', 'the robot is in view');
  });
});

test('Learn step 2: 400 trials, and the scattering angle peaks straight behind the post', async () => {
  await onStep(2, async (page) => {
    await untilData(page, 'trials', 'v === "400"', 240_000);
    await untilData(page, 'theta-peak-deg', 'v !== ""', 10_000);
    const peak = await number(page, 'theta-peak-deg');
    const spread = await number(page, 'theta-70-deg');
    console.log(`step 2: peak at ${peak}°, theta_70 ${spread}°`);
    assert.ok(Math.abs(peak) <= 3, `the angle peaks at ${peak}°, not at zero`);
    assert.ok(spread < 10, `most heads go straight on: theta_70 ${spread}°`);
  });
});

test('Learn step 3: the collision states are shown, and the turn grows in a line with the contact', async () => {
  await onStep(3, async (page) => {
    await untilData(page, 'trials', 'v === "200"', 240_000);
    await untilData(page, 'turn-r', 'v !== ""', 10_000);
    assert.equal(await canvasData(page, 'views-open'), 'states');
    const slope = await number(page, 'turn-slope-deg');
    const r = await number(page, 'turn-r');
    console.log(`step 3: |theta| grows by ${slope}° per rad of omega tau, r = ${r}`);
    assert.ok(slope > 5 && r > 0.6, `slope ${slope}° per rad, r ${r}`);
    const bottom = await number(page, 'windows-bottom');
    assert.ok(bottom > 0 && bottom <= 768, `the window ends at ${bottom} of 768 px`);
  });
});

test('Learn step 4: the particle model is beside the trials, and its dashed path is drawn', async () => {
  await onStep(4, async (page) => {
    await untilData(page, 'trials', 'v === "60"', 180_000);
    await untilData(page, 'model-path-points', 'Number(v) > 100', 30_000);
    assert.ok(await number(page, 'model-allowed') > 0, 'the model allows some states');
    assert.equal(await canvasData(page, 'views-open'), 'states');
  });
});

test('Learn step 5: Next from one post to the row; the row spreads the heads wider', async () => {
  await onStep(5, async (page) => {
    await untilData(page, 'trials', 'v === "400"', 240_000);
    await untilData(page, 'theta-70-deg', 'v !== ""', 10_000);
    const single = await number(page, 'theta-70-deg');
    // Next three times: each sets its step up in place of the one before.
    for (const next of [3, 4, 5]) {
      await press(page, 'learn-next-at');
      await untilData(page, 'learn-step', `v === "${next}"`, 10_000);
    }
    assert.equal(await canvasData(page, 'views-open'), '', 'the state view is closed for the row');
    assert.equal(await canvasData(page, 'posts'), '5', 'a row of five posts');
    await untilData(page, 'trials', 'v === "400"', 240_000);
    await untilData(page, 'theta-70-deg', 'v !== ""', 10_000);
    const row = await number(page, 'theta-70-deg');
    console.log(`step 5: theta_70 ${single}° behind one post, ${row}° behind the row`);
    assert.ok(row > 1.5 * single, `the row spreads wider: ${row}° against ${single}°`);
  }, '?learn=2');
});

test('Learn step 6: the field spreads the heading at the rate single collisions predict', async () => {
  await onStep(6, async (page) => {
    await untilData(page, 'field-reference', 'v === "40"', 120_000);
    await untilData(page, 'trials', 'v === "20"', 300_000);
    assert.ok(Number(await canvasData(page, 'workers')) >= 1, 'the field ran in the background workers');
    await untilData(page, 'field-spread-rate', 'v !== ""', 10_000);
    const rate = await number(page, 'field-spread-rate');
    const [low, high] = (await canvasData(page, 'field-prediction-interval')).split(',').map(Number);
    console.log(`step 6: ${rate} rad²/m simulated, predicted [${low}, ${high}]`);
    assert.ok(rate >= low && rate <= high, `${rate} outside [${low}, ${high}]`);
    const bottom = await number(page, 'windows-bottom');
    assert.ok(bottom > 0 && bottom <= 768, `the Field window ends at ${bottom} of 768 px`);
  });
});

test('Learn step 7: Next from the field closes it and fits the view on the soft-servo robot', async () => {
  await onStep(7, async (page) => {
    // Once the field's own trials run, the camera is on the field, far from one post.
    await untilData(page, 'field-reference', 'v === "40"', 180_000);
    await press(page, 'learn-next-at');
    await untilData(page, 'learn-step', 'v === "7"', 10_000);
    await untilData(page, 'engine', 'v === "compliant"', 10_000);
    // (The key tells the last frame's windows: it empties a frame after the click.)
    await untilData(page, 'windows-bottom', 'v === ""', 5_000);
    // Before the post, on it, and past it, the robot stays in view.
    for (const time of [1, 7, 11]) {
      await untilData(page, 'sim-time', `Number(v) > ${time}`, 60_000);
      assert.equal(await canvasData(page, 'head-visible'), 'true', `the robot is in view at ${time} s`);
    }
  }, '?learn=6');
});

test('Learn step 8: a longer body with the same wave scatters as the paper\'s', async () => {
  await onStep(8, async (page) => {
    await untilData(page, 'segments', 'v === "19"', 10_000);
    assert.equal(await canvasData(page, 'waves'), '1.5');
    await untilData(page, 'trials', 'v === "300"', 240_000);
    await untilData(page, 'theta-70-deg', 'v !== ""', 10_000);
    const spread = await number(page, 'theta-70-deg');
    console.log(`step 8: 19 segments carrying 1.5 waves, theta_70 ${spread}°`);
    // The same trials as `scatter bodies` runs for this body (seed 1, 300 trials), with the
    // same bits: its theta_70 is 4.798° [3.8, 6.3] (the paper's body's 4.45°).
    assert.equal(spread, 4.8, `theta_70 ${spread}°`);
    assert.equal(await canvasData(page, 'head-visible'), 'true', 'the robot is in view');
  });
});

test('Learn step 9: a tethered post gives way, and the robot turns less', async () => {
  await onStep(9, async (page) => {
    await untilData(page, 'post-give', 'v === "tethered"', 10_000);
    // The live snake pushes the post aside before the ensemble's trials take the workers.
    await untilData(page, 'post-moved-cm', 'Number(v) > 0.5', 120_000);
    console.log(`step 9: the live run moved the post ${await canvasData(page, 'post-moved-cm')} cm`);
    await untilData(page, 'trials', 'v === "300"', 240_000);
    await untilData(page, 'theta-70-deg', 'v !== ""', 10_000);
    const spread = await number(page, 'theta-70-deg');
    console.log(`step 9: theta_70 ${spread}°`);
    // The same 300 trials as `scatter ensemble --trials 300 --seed 1 --post-mass 0.2
    // --tether-stiffness 100 --tether-damping 4.47213595499958`, with the same bits.
    assert.equal(spread, STEP_9_THETA_70, `theta_70 ${spread}°`);
    assert.equal(await canvasData(page, 'head-visible'), 'true', 'the robot is in view');
  });
});

test('on a phone at three pixels per point, Next turns through every Learn step', async () => {
  const { browser, page, problems } = await openLab('?learn=1', {
    screen: { width: 390, height: 844, scale: 3 },
  });
  try {
    for (let n = 1; n <= 11; n++) {
      await untilData(page, 'learn-step', `v === "${n}"`, 10_000);
      // Long enough for the robot to reach the post and an ensemble to build up.
      await page.waitForTimeout(5000);
      await page.screenshot({ path: `${shots}/learn-step-${n}-phone.png` });
      assert.equal(await canvasData(page, 'message'), '', `step ${n}: no message`);
      if (n < 11) await press(page, 'learn-next-at');
    }
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});
