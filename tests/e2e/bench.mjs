// Browser throughput benchmark (not a test; prints figures): runs a default single-post
// ensemble in the built page through the app's link and status hook, and reports the wall
// time, trials/s, the workers' wall time per trial, the page's frame times meanwhile, and the
// efficiency: trials/s achieved over the ideal, workers / the workers' mean trial time, which
// is the share of the workers' time spent running trials. It is read from the status hook's
// updates as the page makes them, on the page's clock; `efficiency_polled` is the same from
// this script's own reads and clock, which lag behind a busy page.
// THROTTLE_MS=T slows the page's frames: a long task of T ms on the page's thread every T +
// 20 ms, as a busy tab or a slow device would have, to show that the workers keep working.
//   LAB_URL=http://127.0.0.1:PORT/ TRIALS=1000 WORKERS=1 THROTTLE_MS=250 node tests/e2e/bench.mjs
import { chromium } from 'playwright-core';
import { ARGS, url } from './harness.mjs';

const trials = Number(process.env.TRIALS ?? 1000);
const workers = process.env.WORKERS;
const throttle = Number(process.env.THROTTLE_MS ?? 0);

const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ARGS });
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const config = encodeURIComponent(JSON.stringify({ trials, seed: 1 }));
  const pool = workers === undefined ? '' : `&workers=${workers}`;
  await page.goto(`${url}?config=${config}&run${pool}`);
  await page.waitForSelector('#lab_canvas[data-ready="true"]', { timeout: 60_000 });
  // Frame intervals from the page's own animation frames, while the ensemble runs.
  await page.evaluate(() => {
    window.__frames = [];
    let last = performance.now();
    const tick = (now) => { window.__frames.push(now - last); last = now; requestAnimationFrame(tick); };
    requestAnimationFrame(tick);
  });
  if (throttle > 0) {
    await page.evaluate((ms) => {
      setInterval(() => { const t = performance.now(); while (performance.now() - t < ms) { /* busy */ } }, ms + 20);
    }, throttle);
  }
  // The status hook's trials and busy time as the page itself sets them, on its own clock:
  // the same efficiency without this script's polling delay at either end.
  await page.evaluate(() => {
    const canvas = document.querySelector('#lab_canvas');
    window.__status = [];
    const note = () => window.__status.push([
      performance.now(), Number(canvas.getAttribute('data-trials')),
      Number(canvas.getAttribute('data-worker-busy-s')),
    ]);
    new MutationObserver(note).observe(canvas, { attributeFilter: ['data-trials', 'data-worker-busy-s'] });
  });
  const read = (k) => page.$eval('#lab_canvas', (c, key) => c.getAttribute(`data-${key}`), k);
  const began = Date.now();
  // The workers' busy time and the trials finished before the clock started.
  const [busy0, done0] = [Number(await read('worker-busy-s') ?? 0) || 0, Number(await read('trials') ?? 0) || 0];
  // The app's own CPU time per frame (eframe's measure, without the software renderer's).
  const cpu = [];
  while (Number(await read('trials')) < trials) {
    if (Date.now() - began > 3_600_000) throw new Error('the ensemble did not finish in an hour');
    await page.waitForTimeout(250);
    const ms = Number(await read('cpu-ms'));
    if (Number.isFinite(ms)) cpu.push(ms);
  }
  const seconds = (Date.now() - began) / 1000;
  cpu.sort((a, b) => a - b);
  const frames = (await page.evaluate(() => window.__frames)).slice(1).sort((a, b) => a - b);
  const q = (p) => frames[Math.min(frames.length - 1, Math.floor(p * frames.length))];
  const size = Number(await read('workers'));
  const workerMs = Number(await read('worker-ms'));
  const busy = Number(await read('worker-busy-s')) - busy0;
  console.log(JSON.stringify({
    trials,
    workers: size,
    throttle_ms: throttle,
    fingerprint: await read('fingerprint'),
    wall_s: Number(seconds.toFixed(1)),
    trials_per_s: Number(((trials - done0) / seconds).toFixed(2)),
    worker_ms_per_trial_median: workerMs,
    worker_ms_per_trial_mean: Number((1000 * busy / (trials - done0)).toFixed(1)),
    trials_before_clock: done0,
    // The share of the workers' time spent running trials, between this script's reads: low,
    // because a read waits behind the page's thread (seconds, when it is throttled), and the
    // clock started before the first read.
    efficiency_polled: Number((busy / (size * seconds)).toFixed(3)),
    app_cpu_ms_per_frame_median: cpu.length ? cpu[Math.floor(cpu.length / 2)] : null,
    app_cpu_ms_per_frame_p95: cpu.length ? cpu[Math.floor(0.95 * cpu.length)] : null,
    frame_ms_median: Number(q(0.5).toFixed(1)),
    frame_ms_p95: Number(q(0.95).toFixed(1)),
    frames: frames.length,
    // The same share from the page's own updates: from the first one seen to the one that
    // reached the total, busy time and clock read together in the same frame at both ends.
    efficiency: await page.evaluate(([size, total]) => {
      const seen = window.__status.filter(([, n, b]) => Number.isFinite(n) && Number.isFinite(b));
      const last = seen.find(([, n]) => n >= total);
      if (!seen.length || !last || last === seen[0]) return null;
      const [t0, , b0] = seen[0];
      const [t1, , b1] = last;
      return Number(((b1 - b0) / (size * (t1 - t0) / 1000)).toFixed(3));
    }, [size, trials]),
  }));
} finally {
  await browser.close();
}
