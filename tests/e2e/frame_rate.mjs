// Frame-rate benchmark (not a test; prints figures): the built page's idle live run at
// 1280 x 800, as the lab draws it (a WebGL 2 canvas without multisampling) and with the
// browser's default 4x multisampling forced back on, ROUNDS (3) loads of each, taken in turn
// so that both see the same machine. Frames are counted over 5 s from the status hook.
//   LAB_URL=http://127.0.0.1:PORT/ node tests/e2e/frame_rate.mjs
import { openLab } from './harness.mjs';

const rounds = Number(process.env.ROUNDS ?? 3);

/// Puts back the browser's default: every WebGL context asked for with multisampling.
const multisampled = () => {
  const get = HTMLCanvasElement.prototype.getContext;
  HTMLCanvasElement.prototype.getContext = function (kind, options) {
    return get.call(this, kind, kind.startsWith('webgl') ? { ...(options || {}), antialias: true } : options);
  };
};

async function framesPerSecond(init) {
  const { browser, page } = await openLab('', { init });
  try {
    await page.waitForTimeout(2000);
    const frames = () => page.$eval('#lab_canvas', (c) => Number(c.dataset.frames));
    const before = await frames();
    await page.waitForTimeout(5000);
    const antialias = await page.evaluate(
      () => document.getElementById('lab_canvas').getContext('webgl2').getContextAttributes().antialias,
    );
    return { fps: ((await frames()) - before) / 5, antialias };
  } finally {
    await browser.close();
  }
}

const runs = { lab: [], multisampled: [] };
console.log('| load | as the lab draws (frames/s) | multisampled (frames/s) |');
console.log('| --- | --- | --- |');
for (let r = 1; r <= rounds; r++) {
  const lab = await framesPerSecond();
  const forced = await framesPerSecond(multisampled);
  if (lab.antialias || !forced.antialias) throw new Error('the canvas was not made as asked');
  runs.lab.push(lab.fps);
  runs.multisampled.push(forced.fps);
  console.log(`| ${r} | ${lab.fps} | ${forced.fps} |`);
}
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const [a, b] = [median(runs.lab), median(runs.multisampled)];
console.log(`| median | ${a} | ${b} |`);
console.log(`without multisampling the page draws ${(a / b).toFixed(2)} times as many frames`);
