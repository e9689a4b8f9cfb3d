// First-frame benchmark (not a test; prints figures): loads the built page LOADS times (5) in
// one headless Chromium and reports, from the page's own clock (ms after navigation), when its
// wasm had arrived, when the lab's first frame was drawn (its status hook says `ready`), and
// when the next animation frame came, by which the browser had put the first one on screen.
// A poll from outside would add its own latency; a watcher installed before the page's own
// scripts does not.
//   LAB_URL=http://127.0.0.1:PORT/ node tests/e2e/first_frame.mjs
import { chromium } from 'playwright-core';
import { ARGS, url } from './harness.mjs';

const loads = Number(process.env.LOADS ?? 5);

/// Runs in the page before its scripts: notes when `data-ready` appears on the canvas.
const watch = () => {
  window.firstFrame = {};
  const observe = () => {
    const canvas = document.getElementById('lab_canvas');
    new MutationObserver(() => {
      if (canvas.getAttribute('data-ready') === 'true' && !window.firstFrame.drawn) {
        window.firstFrame.drawn = performance.now();
        requestAnimationFrame(() => { window.firstFrame.shown = performance.now(); });
      }
    }).observe(canvas, { attributes: true });
  };
  document.addEventListener('DOMContentLoaded', observe);
};

const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ARGS });
try {
  const rows = [];
  for (let k = 0; k < loads; k += 1) {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 }, serviceWorkers: 'block' });
    await page.addInitScript(watch);
    await page.goto(url, { waitUntil: 'commit' });
    await page.waitForFunction(() => window.firstFrame?.shown, null, { timeout: 60_000 });
    rows.push(await page.evaluate(() => ({
      wasm: Math.max(...performance.getEntriesByType('resource')
        .filter((r) => r.name.endsWith('.wasm')).map((r) => r.responseEnd)),
      drawn: window.firstFrame.drawn,
      shown: window.firstFrame.shown,
    })));
    await page.close();
  }
  const median = (key) => {
    const v = rows.map((r) => r[key]).sort((a, b) => a - b);
    return Math.round(v[Math.floor(v.length / 2)]);
  };
  console.log('| load | wasm arrived (ms) | first frame drawn (ms) | on screen (ms) |');
  console.log('| --- | --- | --- | --- |');
  rows.forEach((r, k) => console.log(`| ${k + 1} | ${Math.round(r.wasm)} | ${Math.round(r.drawn)} | ${Math.round(r.shown)} |`));
  console.log(`| median | ${median('wasm')} | ${median('drawn')} | ${median('shown')} |`);
} finally {
  await browser.close();
}
