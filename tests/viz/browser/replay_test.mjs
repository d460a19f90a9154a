// The replay page of `pushgrasp view` in a real browser (Debian's chromium, headless, WebGL on
// SwiftShader), driven by playwright-core; ctest runs it (label browser) on the run folder its
// fixture made with `pushgrasp run --max-actions 2 --view`:
//   node replay_test.mjs --cli build/release/apps/pushgrasp --run RUN_DIR --out OUT_DIR
// 1. The run's replay.html from a file:// URL: no console errors, a WebGL canvas with pixels that
//    are not the background, the slider moved to the last step (End key) shows summary.json's
//    counts; a screenshot goes to OUT_DIR/replay.png.
// 2. A copy of the run folder without one step's depth frame: the page opens and names the file.
// 3. A copy with a malformed log line: `pushgrasp view` exits 3 naming the line, no page.
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

// playwright-core 1.66 needs Node.js 20 or newer (its package.json's engines); Debian 12's own
// nodejs is 18, so on a machine with only that the test is skipped (ctest SKIP_RETURN_CODE 77).
if (Number.parseInt(process.versions.node, 10) < 20) {
  console.log(`skipped: playwright-core needs Node.js >= 20, this is ${process.versions.node}`);
  process.exit(77);
}

let chromium;
try {
  ({ chromium } = await import('playwright-core'));
} catch (e) {
  throw new Error(`playwright-core is not installed in tests/viz/browser/node_modules: ` +
    `scripts/install-deps runs npm ci there (${e.message})`);
}

const args = Object.fromEntries(process.argv.slice(2).reduce((acc, a, i, all) => {
  if (a.startsWith('--')) acc.push([a.slice(2), all[i + 1]]);
  return acc;
}, []));
for (const k of ['cli', 'run', 'out']) {
  if (!args[k]) throw new Error(`usage: replay_test.mjs --cli PUSHGRASP --run RUN_DIR --out OUT_DIR (no --${k})`);
}
const chromiumPath = process.env.PUSHGRASP_CHROMIUM || '/usr/bin/chromium';
if (!fs.existsSync(chromiumPath)) {
  throw new Error(`${chromiumPath} not found: scripts/install-deps installs Debian's chromium`);
}
fs.rmSync(args.out, { recursive: true, force: true });
fs.mkdirSync(args.out, { recursive: true });

let passed = 0, failed = 0;
const check = (ok, what) => {
  if (ok) { passed += 1; console.log(`ok: ${what}`); }
  else { failed += 1; console.log(`FAILED: ${what}`); }
};

const page0 = path.join(args.run, 'replay.html');
const summary = JSON.parse(fs.readFileSync(path.join(args.run, 'summary.json'), 'utf8'));
check(fs.existsSync(page0), `${page0} written by run --view`);
console.log(`replay.html: ${(fs.statSync(page0).size / 1e6).toFixed(2)} MB`);

const browser = await chromium.launch({
  executablePath: chromiumPath,
  args: ['--headless=new', '--no-sandbox', '--use-gl=swiftshader', '--enable-unsafe-swiftshader',
    '--disable-dev-shm-usage'],
});
try {
  const open = async (file) => {
    const context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
    const page = await context.newPage();
    const errors = [];
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    page.on('pageerror', (e) => errors.push(String(e)));
    await page.goto(pathToFileURL(path.resolve(file)).href);
    await page.waitForFunction(() => window.__replay && (window.__replay.ready || window.__replay.errors.length), null, { timeout: 60000 });
    await page.waitForFunction(() => window.__replay.renders > 0 || window.__replay.errors.length, null, { timeout: 30000 });
    return { page, errors, context };
  };
  // Pixels of the canvas that are not the background (#14141e).
  const foreground = (page) => page.evaluate(() => {
    const canvas = document.querySelector('#view canvas');
    const c = document.createElement('canvas');
    c.width = canvas.width; c.height = canvas.height;
    const g = c.getContext('2d');
    g.drawImage(canvas, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (Math.abs(d[i] - 0x14) + Math.abs(d[i + 1] - 0x14) + Math.abs(d[i + 2] - 0x1e) > 30) n += 1;
    }
    return { n, total: d.length / 4 };
  });
  const counts = (page) => page.evaluate(() => ({
    stones: Number(document.getElementById('count-stones').textContent),
    grasps: Number(document.getElementById('count-grasps').textContent),
    pushes: Number(document.getElementById('count-pushes').textContent),
    step: window.__replay.step,
    steps: window.__replay.steps,
  }));

  // 1. The run's replay.
  {
    const { page, errors, context } = await open(page0);
    const state = await page.evaluate(() => window.__replay);
    check(state.errors.length === 0, `the page reports no error (${state.errors.join('; ')})`);
    if (state.errors.length) throw new Error(`the page failed: ${state.errors.join('; ')}`);
    check(state.steps >= 2, `${state.steps} steps`);
    const px = await foreground(page);
    check(px.n > 0.01 * px.total, `the WebGL canvas shows the scene (${px.n} of ${px.total} pixels not background)`);
    const first = await counts(page);
    check(first.step === 0, 'the replay opens at the first step');
    await page.focus('#step');
    await page.keyboard.press('End');
    await page.waitForFunction(() => window.__replay.step === window.__replay.steps - 1);
    const last = await counts(page);
    const want = { stones: summary.stones_collected, grasps: summary.grasps, pushes: summary.pushes };
    check(last.stones === want.stones && last.grasps === want.grasps && last.pushes === want.pushes,
      `the last step shows summary.json's counts: ${JSON.stringify(last)} vs ${JSON.stringify(want)}`);
    check(JSON.stringify(first) !== JSON.stringify(last), 'moving the slider changed the step and its counts');
    await page.keyboard.press('Home');
    await page.waitForFunction(() => window.__replay.step === 0);
    // The truth layer and the step buttons work too.
    if (await page.$('#layer-truth')) await page.check('#layer-truth');
    await page.click('#next');
    await page.waitForFunction(() => window.__replay.step === 1);
    await page.waitForTimeout(300);
    await page.screenshot({ path: path.join(args.out, 'replay.png') });
    check(fs.statSync(path.join(args.out, 'replay.png')).size > 10000, `screenshot ${path.join(args.out, 'replay.png')}`);
    check(errors.length === 0, `no console errors (${errors.join('; ')})`);
    await context.close();
  }

  // 2. A step's depth frame missing.
  {
    const dir = path.join(args.out, 'missing-step');
    fs.cpSync(args.run, dir, { recursive: true });
    fs.rmSync(path.join(dir, 'replay.html'));
    const gone = path.join('steps', '001.depth.png');
    fs.rmSync(path.join(dir, gone));
    const r = spawnSync(args.cli, ['view', dir], { encoding: 'utf8' });
    check(r.status === 0, `pushgrasp view without ${gone} exits 0 (${r.status}: ${r.stderr.trim()})`);
    const { page, errors, context } = await open(path.join(dir, 'replay.html'));
    await page.focus('#step');
    await page.keyboard.press('ArrowRight');
    await page.waitForFunction(() => window.__replay.step === 1);
    const text = await page.textContent('#missing');
    check(text.includes('steps/001.depth.png'), `step 2 says its frame is missing: "${text}"`);
    const px = await foreground(page);
    check(px.n > 0, 'the scene is still drawn');
    check(errors.length === 0, `no console errors (${errors.join('; ')})`);
    await context.close();
  }
} finally {
  await browser.close();
}

// 3. A malformed log line.
{
  const dir = path.join(args.out, 'malformed-log');
  fs.cpSync(args.run, dir, { recursive: true });
  fs.rmSync(path.join(dir, 'replay.html'));
  const lines = fs.readFileSync(path.join(dir, 'log.jsonl'), 'utf8').split('\n');
  lines[2] = lines[2].slice(0, Math.floor(lines[2].length / 2));  // a line cut in half
  fs.writeFileSync(path.join(dir, 'log.jsonl'), lines.join('\n'));
  const r = spawnSync(args.cli, ['view', dir], { encoding: 'utf8' });
  check(r.status === 3, `a malformed log line: exit ${r.status} (want 3)`);
  check(r.stderr.includes('log.jsonl line 3: not a JSON object'), `the message names the line: "${r.stderr.trim()}"`);
  check(!fs.existsSync(path.join(dir, 'replay.html')), 'and no page is written');
}

console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
