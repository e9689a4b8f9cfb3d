// The browser's store of finished trials (IndexedDB, with localStorage for the index and for
// batches on their way): it holds far more than localStorage's 5 MB, so a long run reloaded
// late gets back nearly all of it; and what an earlier version of the lab kept in
// localStorage comes across once.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { shots, url, openLab, canvasData, untilData, storedTrials, buttonAt } from './harness.mjs';

// 20,000 trials, each capped at 10 s of simulated time so that they run in CI's minutes (a
// whole trial is some 40 s): every one is still a real trial with its summary and the head
// path it drew, and together they pass the 4 MB the lab kept when it used localStorage alone.
const BIG = { trials: 20000, seed: 7, time_cap: 10 };
const BIG_CONFIG = encodeURIComponent(JSON.stringify(BIG));
const RELOAD_AT = 15000;

// The fingerprint of the 20,000 trials run in one go: the command line's (scripts/e2e passes
// it as STORE_FINGERPRINT), or else an uninterrupted run in a fresh page.
async function uninterrupted() {
  if (process.env.STORE_FINGERPRINT) return process.env.STORE_FINGERPRINT;
  const { browser, page } = await openLab(`?config=${BIG_CONFIG}&run`);
  try {
    await untilData(page, 'fingerprint', 'v && v.length === 16', 3_600_000);
    return await canvasData(page, 'fingerprint');
  } finally {
    await browser.close();
  }
}

test('20,000 trials reloaded after 15,000 keep nearly all of them, resume, and end on the command line\'s fingerprint', async () => {
  const want = await uninterrupted();
  const { browser, page, problems } = await openLab(`?config=${BIG_CONFIG}&run`);
  try {
    const began = Date.now();
    await untilData(page, 'trials', `Number(v) >= ${RELOAD_AT}`, 1_800_000);
    const done = Number(await canvasData(page, 'trials'));
    const stored = await page.evaluate(storedTrials);
    const [used, most] = (await canvasData(page, 'store')).split('/').map(Number);
    console.log(`${done} trials in ${((Date.now() - began) / 1000).toFixed(0)} s; ${stored.trials} ` +
      `stored, ${(stored.chars / 1e6).toFixed(1)} M characters (${(stored.chars / stored.trials).toFixed(0)} ` +
      `a trial); the lab counts ${used} of at most ${most}`);
    assert.ok(stored.chars > 4e6, 'more than the 4 MB localStorage held');
    assert.ok(most > stored.chars, 'the bound is the browser\'s quota, not 4 MB');
    await page.reload();
    await page.waitForSelector('#lab_canvas[data-ready="true"]', { timeout: 120_000 });
    await untilData(page, 'kept', `/^\\d+\\/${BIG.trials}$/.test(v ?? '')`, 60_000);
    const [kept] = (await canvasData(page, 'kept')).split('/').map(Number);
    console.log(`reloaded after ${done} trials: ${kept} kept`);
    assert.ok(kept >= 14900, `${kept} of ${done} kept`);
    await page.screenshot({ path: `${shots}/store-offer.png` });
    const [x, y] = await buttonAt(page, 'resume-at');
    await page.mouse.click(x, y);
    await untilData(page, 'trials-resumed', `Number(v) === ${kept}`, 60_000);
    await untilData(page, 'trials', `v === '${BIG.trials}'`, 1_800_000);
    await untilData(page, 'fingerprint', 'v && v.length === 16', 30_000);
    assert.equal(await canvasData(page, 'fingerprint'), want, 'the resumed ensemble is the uninterrupted one');
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});

test('trials an earlier version kept in localStorage move to IndexedDB once, and are offered', async () => {
  const config = encodeURIComponent(JSON.stringify({ trials: 400, seed: 3 }));
  const { browser, page, problems } = await openLab(`?config=${config}&run`);
  try {
    await untilData(page, 'trials', 'Number(v) >= 48', 180_000);
    const address = page.url();
    // Off the lab to another page of the site (its icon), where the store is put back as an
    // earlier version left it: every batch in localStorage, no IndexedDB.
    await page.goto(`${url}icon.svg`);
    // (That page has no favicon: the browser's 404 for it is not the lab's.)
    const lab = problems.length;
    const moved = await page.evaluate(async (count) => {
      const before = await new Function(`return (${count})(true)`)();
      for (const [k, v] of before.batches) localStorage.setItem(k, v);
      // (Blocked at first if the browser keeps the lab's page in its back-forward cache, until
      // it lets that page go.)
      await new Promise((resolve, reject) => {
        const gone = indexedDB.deleteDatabase('snake-scatter');
        gone.onsuccess = resolve;
        gone.onerror = () => reject(gone.error);
      });
      const after = await new Function(`return (${count})()`)();
      return { before: before.trials, staged: after.staged, trials: after.trials };
    }, storedTrials.toString());
    console.log(`${moved.before} trials stored; put back in ${moved.staged} localStorage batches`);
    assert.equal(moved.trials, moved.before, 'the same trials, in localStorage');
    assert.ok(moved.staged > 0 && moved.trials >= 48);
    problems.splice(lab, Infinity, ...problems.slice(lab).filter((p) => !/404/.test(p)));
    await page.goto(address);
    await page.waitForSelector('#lab_canvas[data-ready="true"]', { timeout: 60_000 });
    await untilData(page, 'kept', 'v === \'' + moved.trials + '/400\'', 20_000);
    await page.screenshot({ path: `${shots}/store-moved.png` });
    // Across once: localStorage no longer holds them, IndexedDB does.
    await page.waitForFunction(async (count) => {
      const s = await new Function(`return (${count})()`)();
      return s.staged === 0;
    }, storedTrials.toString(), { timeout: 10_000, polling: 250 });
    const after = await page.evaluate(storedTrials);
    assert.equal(after.trials, moved.trials, 'every trial came across');
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});
