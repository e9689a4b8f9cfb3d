// What the end-to-end tests share: where the page is, where screenshots go, Chromium's
// flags, and opening the lab and reading its status hook.
import assert from 'node:assert/strict';
import { chromium } from 'playwright-core';

export const url = process.env.LAB_URL ?? 'http://127.0.0.1:8080/';
export const shots = process.env.SHOT_DIR ?? '.';

export const ARGS = [
  '--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', '--disable-background-networking',
  '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic',
];

/// Opens the lab at `path` in a new browser (service workers blocked unless `options` say
/// otherwise) and waits for its first frame. Collects console errors and page errors, and
/// console warnings apart from the software renderer's own.
///
/// `screen: { width, height, scale }` gives a high-DPI screen as a real one is: Chromium's own
/// `--force-device-scale-factor`, and only the CSS size emulated (a device scale factor of 0
/// keeps the real one). Playwright's `deviceScaleFactor` emulation leaves the canvas's backing
/// store at its CSS size, a picture no phone shows.
export async function openLab(path = '', options = {}) {
  const args = options.screen ? [...ARGS, `--force-device-scale-factor=${options.screen.scale}`] : ARGS;
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args });
  return { browser, ...(await openPage(browser, path, options)) };
}

/// As [`openLab`], in a browser already open: a new page in a context of its own (its own
/// storage, as on a first visit). `screen` needs the browser's scale to be the one asked for.
export async function openPage(browser, path = '', { init, screen, ...options } = {}) {
  // A context of its own (not `browser.newPage`'s), so that a second tab can open in it.
  const context = await browser.newContext({
    viewport: screen ? null : { width: 1280, height: 800 }, serviceWorkers: 'block', ...options,
  });
  const page = await context.newPage();
  if (screen) {
    const cdp = await page.context().newCDPSession(page);
    await cdp.send('Emulation.setDeviceMetricsOverride', {
      width: screen.width, height: screen.height, deviceScaleFactor: 0, mobile: false,
    });
  }
  // A script to run in the page before its own (`options.init`), e.g. to listen in on an API.
  if (init) await page.addInitScript(init);
  return visit(page, path);
}

/// A second tab of the lab at `path`, in the browser context (the storage) of `page`.
export async function openTab(page, path = '') {
  return visit(await page.context().newPage(), path);
}

/// Opens the lab at `path` in `page`, collecting its problems, and waits for its first frame.
async function visit(page, path) {
  const problems = [];
  const warnings = [];
  page.on('console', (msg) => {
    if (msg.type() === 'error') problems.push(`console: ${msg.text()}`);
    if (msg.type() === 'warning' && !/GL Driver Message|Service Worker registration blocked/.test(msg.text())) {
      warnings.push(msg.text());
    }
  });
  page.on('pageerror', (err) => problems.push(`page error: ${err.message}`));
  const started = Date.now();
  await page.goto(url + path);
  await page.waitForSelector('#lab_canvas[data-ready="true"]', { timeout: 60_000 });
  const firstFrameMs = Date.now() - started;
  return { page, problems, warnings, firstFrameMs };
}

/// The status hook's `data-<key>` on the canvas.
export const canvasData = (page, key) =>
  page.$eval('#lab_canvas', (c, k) => c.getAttribute(`data-${k}`), key);

/// Where the lab drew one of its buttons (its status hook says, as `data-<key>`), as page
/// coordinates.
export async function buttonAt(page, key) {
  const at = await canvasData(page, key);
  assert.match(at ?? '', /^\d+,\d+$/, `the lab reports where ${key} is`);
  return at.split(',').map(Number);
}

/// An `x,y` status value as a point.
export const pointOf = (text) => {
  const [x, y] = text.split(',').map(Number);
  return { x, y };
};

/// Waits until the status value `key`, as `v`, passes the JavaScript expression `test`.
export const untilData = (page, key, test, timeout) =>
  page.waitForFunction(
    ([k, t]) => new Function('v', `return ${t}`)(document.querySelector('#lab_canvas')?.getAttribute(`data-${k}`)),
    [key, test],
    { timeout, polling: 250 },
  );

/// Run in the page (`page.evaluate(storedTrials)`): the trials the lab has written to its
/// store, and their characters (and, `withBatches`, every batch as `[key, text]`). Batches `snake-scatter/kept/v1/<plan>/<n>` of one line a trial
/// live in IndexedDB (database `snake-scatter`, store `kept`), and in localStorage until
/// IndexedDB has them; localStorage is read first, at once, so a batch that moves across while
/// IndexedDB is read is still counted.
export async function storedTrials(withBatches = false) {
  const batch = /^snake-scatter\/kept\/v1\/[0-9a-f]{16}\/\d+$/;
  const batches = new Map();
  for (const k of Object.keys(localStorage).filter((k) => batch.test(k))) {
    batches.set(k, localStorage.getItem(k) ?? '');
  }
  // Opened only if it is there (opening would make it, without the lab's store).
  const there = (await indexedDB.databases()).some((d) => d.name === 'snake-scatter');
  const db = there && await new Promise((resolve, reject) => {
    const open = indexedDB.open('snake-scatter');
    open.onsuccess = () => resolve(open.result);
    open.onerror = () => reject(open.error);
  });
  if (db && db.objectStoreNames.contains('kept')) {
    const store = db.transaction('kept').objectStore('kept');
    const all = (req) => new Promise((resolve, reject) => {
      req.onsuccess = () => resolve(req.result);
      req.onerror = () => reject(req.error);
    });
    const [keys, values] = await Promise.all([all(store.getAllKeys()), all(store.getAll())]);
    keys.forEach((k, i) => { if (batch.test(k) && !batches.has(k)) batches.set(k, values[i]); });
  }
  if (db) db.close();
  let trials = 0;
  let chars = 0;
  for (const [k, v] of batches) {
    trials += v.split('\n').filter(Boolean).length;
    chars += k.length + v.length;
  }
  const staged = Object.keys(localStorage).filter((k) => batch.test(k)).length;
  return { trials, chars, staged, ...(withBatches ? { batches: [...batches] } : {}) };
}
