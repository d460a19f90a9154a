// A screenshot of a replay page (docs/replay.png is one):
//   node screenshot.mjs PAGE.html OUT.png [--step N] [--zoom WHEEL] [--truth] [--width W --height H]
// --step is 1-based; --zoom scrolls the wheel by that much over the view (negative: closer).
import { chromium } from 'playwright-core';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [file, out, ...rest] = process.argv.slice(2);
if (!file || !out) throw new Error('usage: screenshot.mjs PAGE.html OUT.png [--step N] [--zoom D] [--truth]');
const opt = (name, fallback) => {
  const i = rest.indexOf(`--${name}`);
  return i < 0 ? fallback : rest[i + 1];
};
const browser = await chromium.launch({
  executablePath: process.env.PUSHGRASP_CHROMIUM || '/usr/bin/chromium',
  args: ['--headless=new', '--no-sandbox', '--use-gl=swiftshader', '--enable-unsafe-swiftshader'],
});
const page = await browser.newPage({ viewport: { width: Number(opt('width', 1280)), height: Number(opt('height', 720)) } });
await page.goto(pathToFileURL(path.resolve(file)).href);
await page.waitForFunction(() => window.__replay && window.__replay.ready);
const step = Number(opt('step', 1)) - 1;
await page.$eval('#step', (e, v) => { e.value = String(v); e.dispatchEvent(new Event('input')); }, step);
if (rest.includes('--truth')) await page.check('#layer-truth');
const box = await page.$eval('#view', (e) => { const r = e.getBoundingClientRect(); return { x: r.x + r.width / 2, y: r.y + r.height / 2 }; });
await page.mouse.move(box.x, box.y);
const zoom = Number(opt('zoom', 0));
if (zoom) await page.mouse.wheel(0, zoom);
await page.waitForTimeout(500);
await page.screenshot({ path: out });
await browser.close();
