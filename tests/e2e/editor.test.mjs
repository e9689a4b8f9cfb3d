// End-to-end tests of the post editor on the arena: adding, moving, turning, sizing and
// removing posts and obstacles of other shapes, and undo. The set-up a test reads back is the
// one the address bar carries (the lab keeps it in step with the set-up).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { shots, openLab, canvasData, untilData, buttonAt, pointOf } from './harness.mjs';

/// A link to an empty custom layout.
const EMPTY = `?config=${encodeURIComponent(JSON.stringify({ physics: { posts: { kind: 'custom', posts: [] } } }))}`;

/// The posts of the set-up the address bar carries, once `test(posts)` passes.
async function postsInAddress(page, test) {
  const handle = await page.waitForFunction((t) => {
    const config = new URLSearchParams(location.search).get('config');
    const posts = config && JSON.parse(config).physics?.posts;
    return posts && new Function('p', `return ${t}`)(posts) ? posts : null;
  }, test, { timeout: 20_000, polling: 250 });
  return handle.jsonValue();
}

/// Drags the mouse from `from` to `to` in small steps, a frame's pause between them, so that
/// the lab sees a drag, not a jump.
async function drag(page, from, to, steps = 12) {
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  for (let i = 1; i <= steps; i += 1) {
    const t = i / steps;
    await page.mouse.move(from.x + (to.x - from.x) * t, from.y + (to.y - from.y) * t);
    await page.waitForTimeout(40);
  }
  await page.waitForTimeout(100);
  await page.mouse.up();
}

test('the post editor adds a post by click, deletes it by key, and undoes', async () => {
  const { browser, page, problems } = await openLab(EMPTY);
  try {
    const posts = async () => Number(await canvasData(page, 'posts'));
    assert.equal(await posts(), 0, 'the link gave an empty custom layout');
    // Click the arena (between the controls and the docked Learn panel), above the robot.
    await page.mouse.click(650, 150);
    await untilData(page, 'posts', 'v === "1"', 20_000);
    // The new post is selected; Delete removes it while the pointer is over the arena.
    await page.keyboard.press('Delete');
    await untilData(page, 'posts', 'v === "0"', 20_000);
    await page.keyboard.press('Control+z');
    await untilData(page, 'posts', 'v === "1"', 20_000);
    await page.screenshot({ path: `${shots}/editor.png` });
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});

test('the post editor adds a box, turns it by its handle, sizes it, and removes it', async () => {
  const { browser, page, problems } = await openLab(EMPTY);
  try {
    const [bx, by] = await buttonAt(page, 'add-box-at');
    await page.mouse.click(bx, by);
    await page.waitForTimeout(300);
    await page.mouse.click(650, 150);
    await untilData(page, 'posts', 'v === "1"', 20_000);
    const added = await postsInAddress(page, 'p.kind === "obstacles"');
    assert.equal(added.obstacles.length, 1);
    const box = added.obstacles[0];
    assert.equal(box.shape, 'rectangle', 'a box');
    assert.equal(box.angle, 0, 'along x');
    await page.screenshot({ path: `${shots}/editor-box-added.png` });

    // Its round handle stands out along its length; take it a quarter turn round, to +z.
    await untilData(page, 'turn-handle-at', 'v !== ""', 20_000);
    const turn = pointOf(await canvasData(page, 'turn-handle-at'));
    const scale = Number(await canvasData(page, 'camera-scale'));
    const reach = Math.hypot(box.length, box.width) / 2;
    const out = reach * scale + 16;
    const centre = { x: turn.x - out, y: turn.y };
    await drag(page, turn, { x: centre.x, y: centre.y - out });
    const turned = (await postsInAddress(page, 'p.obstacles?.[0]?.angle > 1')).obstacles[0];
    console.log(`box turned to ${(turned.angle * 180 / Math.PI).toFixed(1)} degrees`);
    assert.ok(Math.abs(turned.angle - Math.PI / 2) < 0.05, `a quarter turn (got ${turned.angle} rad)`);
    assert.equal(turned.length, box.length, 'turning keeps its size');
    assert.deepEqual(turned.centre, box.centre, 'and its place');
    await page.screenshot({ path: `${shots}/editor-box-turned.png` });

    // Its square handle, at a corner, sizes it: drawn out along its length (now up the screen).
    const corner = pointOf(await canvasData(page, 'size-handle-at'));
    await drag(page, corner, { x: corner.x, y: corner.y - 0.05 * scale });
    const sized = (await postsInAddress(page, 'p.obstacles?.[0]?.length > 0.12')).obstacles[0];
    console.log(`box sized to ${(sized.length * 100).toFixed(1)} x ${(sized.width * 100).toFixed(1)} cm`);
    assert.ok(Math.abs(sized.length - 0.2) < 0.01, `10 cm longer (got ${sized.length} m)`);
    assert.ok(Math.abs(sized.width - box.width) < 0.005, `as wide (got ${sized.width} m)`);
    assert.ok(Math.abs(sized.angle - turned.angle) < 1e-9, 'sizing does not turn it');
    await page.screenshot({ path: `${shots}/editor-box-sized.png` });

    // Selected, it goes with the Delete key while the pointer is over the arena.
    await page.mouse.move(650, 300);
    await page.keyboard.press('Delete');
    await untilData(page, 'posts', 'v === "0"', 20_000);
    assert.equal(await canvasData(page, 'message'), '', 'no message');
    assert.deepEqual(problems, [], 'no console errors or page errors');
  } finally {
    await browser.close();
  }
});
