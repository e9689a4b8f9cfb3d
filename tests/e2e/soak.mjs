// Browser soak (not a test; prints figures): runs a long default single-post ensemble in the
// built page and, every EVERY trials, prints the page's JS heap after a forced garbage
// collection, the page's wasm memory, the largest worker's wasm memory, the bytes in
// localStorage, the trials kept (IndexedDB) and their characters per trial, and the growth of
// heap and wasm per trial since the first report.
//   LAB_URL=http://127.0.0.1:PORT/ TRIALS=20000 EVERY=1000 node tests/e2e/soak.mjs
import { chromium } from 'playwright-core';
import { ARGS, url, storedTrials } from './harness.mjs';

const trials = Number(process.env.TRIALS ?? 20000);
const every = Number(process.env.EVERY ?? 1000);

const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ARGS });
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const cdp = await page.context().newCDPSession(page);
  const config = encodeURIComponent(JSON.stringify({ trials, seed: 1 }));
  await page.goto(`${url}?config=${config}&run`);
  await page.waitForSelector('#lab_canvas[data-ready="true"]', { timeout: 60_000 });
  const read = (k) => page.$eval('#lab_canvas', (c, key) => c.getAttribute(`data-${key}`), k);
  const wasmBytes = (target) => target.evaluate(() => globalThis.labWasmMemory?.buffer.byteLength ?? NaN);
  const measure = async () => {
    await cdp.send('HeapProfiler.collectGarbage');
    const heap = await cdp.send('Runtime.getHeapUsage');
    const workers = await Promise.all(page.workers().map((w) => wasmBytes(w).catch(() => NaN)));
    // localStorage (the index, the leases, batches on their way), every key and value as
    // UTF-16 (two bytes a character); and the trials kept, in IndexedDB and localStorage.
    const stored = await page.evaluate(() => 2 * Object.keys(localStorage)
      .reduce((n, k) => n + k.length + (localStorage.getItem(k) ?? '').length, 0));
    const { trials: kept, chars: keptBytes } = await page.evaluate(storedTrials);
    return { heap: heap.usedSize, wasm: await wasmBytes(page), worker: Math.max(...workers), stored, kept, keptBytes };
  };
  const mib = (b) => `${(b / 1048576).toFixed(1)} MiB`;
  const per = (now, then, n) => (n > 0 ? ((now - then) / n).toFixed(1) : '—');
  console.log(`${trials} default trials in headless Chromium, ${await read('workers')} workers`);
  console.log('| trials | page JS heap | page wasm | largest worker wasm | localStorage | trials kept | characters a kept trial | heap + wasm growth since the first report, bytes per trial |');
  console.log('| --- | --- | --- | --- | --- | --- | --- | --- |');
  const began = Date.now();
  let first = null;
  for (let next = every; next <= trials; next += every) {
    while (Number(await read('trials')) < next) {
      if (Date.now() - began > 3 * 3_600_000) throw new Error('the soak did not finish in three hours');
      await page.waitForTimeout(500);
    }
    const done = Number(await read('trials'));
    const m = await measure();
    first ??= { done, ...m };
    const growth = per(m.heap + m.wasm, first.heap + first.wasm, done - first.done);
    const perKept = m.kept > 0 ? (m.keptBytes / m.kept).toFixed(0) : '—';
    console.log(`| ${done} | ${mib(m.heap)} | ${mib(m.wasm)} | ${mib(m.worker)} | ${mib(m.stored)} | ${m.kept} | ${perKept} | ${growth} |`);
  }
  await page.waitForSelector('#lab_canvas[data-fingerprint]', { timeout: 60_000 });
  const seconds = (Date.now() - began) / 1000;
  console.log(`${trials} trials in ${seconds.toFixed(0)} s (${(trials / seconds).toFixed(1)} trials/s); fingerprint ${await read('fingerprint')}`);
} finally {
  await browser.close();
}
