// Profiles a trial in a Web Worker (not a test; prints figures): runs a default ensemble in
// the built page with one worker, attaches the DevTools protocol's sampling profiler to the
// worker, and prints the functions with the most self time, as shares of the samples. The
// page must be a build with the wasm name section kept (scripts/bench profile builds one), or
// every wasm function is a bare index.
//   LAB_URL=http://127.0.0.1:PORT/ TRIALS=300 TOP=25 node tests/e2e/profile.mjs
import { chromium } from 'playwright-core';
import { ARGS, url } from './harness.mjs';

const trials = Number(process.env.TRIALS ?? 300);
const top = Number(process.env.TOP ?? 25);

const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ARGS });
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const config = encodeURIComponent(JSON.stringify({ trials, seed: 1 }));
  await page.goto(`${url}?config=${config}&run&workers=1`);
  await page.waitForSelector('#lab_canvas[data-ready="true"]', { timeout: 60_000 });
  const cdp = await browser.newBrowserCDPSession();
  let worker;
  for (let i = 0; i < 200 && !worker; i++) {
    const { targetInfos } = await cdp.send('Target.getTargets');
    worker = targetInfos.find((t) => t.type === 'worker');
    if (!worker) await page.waitForTimeout(100);
  }
  if (!worker) throw new Error('no worker target to profile');
  // A non-flat session: the worker's commands go through the browser's session as messages.
  const { sessionId } = await cdp.send('Target.attachToTarget', { targetId: worker.targetId, flatten: false });
  let next = 0;
  const waiting = new Map();
  cdp.on('Target.receivedMessageFromTarget', (e) => {
    const msg = JSON.parse(e.message);
    if (msg.id !== undefined && waiting.has(msg.id)) {
      waiting.get(msg.id)(msg);
      waiting.delete(msg.id);
    }
  });
  const send = (method, params = {}) => new Promise((resolve, reject) => {
    const id = ++next;
    waiting.set(id, (msg) => (msg.error ? reject(new Error(msg.error.message)) : resolve(msg.result)));
    cdp.send('Target.sendMessageToTarget', { sessionId, message: JSON.stringify({ id, method, params }) });
  });
  await send('Profiler.enable');
  await send('Profiler.setSamplingInterval', { interval: 200 });
  await send('Profiler.start');
  const read = (k) => page.$eval('#lab_canvas', (c, key) => c.getAttribute(`data-${key}`), k);
  const began = Date.now();
  while (Number(await read('trials')) < trials) {
    if (Date.now() - began > 1_800_000) throw new Error('the ensemble did not finish in 30 min');
    await page.waitForTimeout(500);
  }
  const { profile } = await send('Profiler.stop');
  const self = new Map();
  let total = 0;
  for (const node of profile.nodes) {
    const name = node.callFrame.functionName || `(${node.callFrame.url || 'anonymous'})`;
    if (name === '(idle)' || name === '(program)') continue;
    self.set(name, (self.get(name) ?? 0) + node.hitCount);
    total += node.hitCount;
  }
  const rows = [...self.entries()].sort((a, b) => b[1] - a[1]).slice(0, top);
  console.log(`| self time | function (${total} samples in the worker, ${trials} trials) |`);
  console.log('| --- | --- |');
  for (const [name, hits] of rows) {
    console.log(`| ${(100 * hits / total).toFixed(1)} % | \`${name.replace(/\|/g, '\\|').slice(0, 110)}\` |`);
  }
} finally {
  await browser.close();
}
