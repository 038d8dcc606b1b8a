// The HTML report in a real browser: Debian's chromium, headless, driven by playwright-core.
// For each report folder in FF_REPORT_DIRS (colon-separated; made by the ctest fixtures in
// tests/CMakeLists.txt) it opens DIR/report/index.html from the file system and fails on any
// console error, page error or failed request; checks that the 3D canvas is not blank (pixel
// variance), that playing a replay advances its frames, and that clicking a grasp in an
// alignment plot opens that grasp in the viewer. Screenshots go to FF_REPORT_ARTIFACTS.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { pathToFileURL } from 'node:url';

// playwright-core is one of the report's npm packages (core/report/web, installed by setup.sh)
const web = process.env.FF_REPORT_WEB || path.resolve(path.dirname(new URL(import.meta.url).pathname), '../../core/report/web');
const { chromium } = createRequire(path.join(web, 'package.json'))('playwright-core');

const dirs = (process.env.FF_REPORT_DIRS || '').split(':').filter(Boolean);
const artifacts = process.env.FF_REPORT_ARTIFACTS || 'report-artifacts';
const executablePath = process.env.FF_CHROMIUM || '/usr/bin/chromium';
fs.mkdirSync(artifacts, { recursive: true });

let browser;
before(async () => {
  assert.ok(dirs.length > 0, 'FF_REPORT_DIRS names no report folder');
  assert.ok(fs.existsSync(executablePath), `${executablePath} not found: install Debian's chromium (bash setup.sh test does)`);
  // SwiftShader: WebGL without a GPU (the CI machines have none)
  browser = await chromium.launch({ executablePath, args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'] });
});
after(async () => { if (browser) await browser.close(); });

// Opens a report and collects everything that went wrong while it loaded and ran.
async function open(dir) {
  const page = await browser.newPage({ viewport: { width: 1000, height: 900 } });
  const problems = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push('console error: ' + m.text()); });
  page.on('pageerror', (e) => problems.push('page error: ' + e.message + ' at ' + (e.stack || '').split('\n').slice(1, 3).join(' | ')));
  page.on('requestfailed', (r) => problems.push('failed request: ' + r.url() + ' ' + (r.failure()?.errorText ?? '')));
  const index = path.join(dir, 'report', 'index.html');
  assert.ok(fs.existsSync(index), index + ' not written');
  await page.goto(pathToFileURL(index).href);
  await page.waitForFunction(() => window.ffReport && window.ffReport.viewer, null, { timeout: 30000 });
  return { page, problems };
}

// Variance of the canvas's luminance, read back from WebGL (the renderer keeps its buffer).
async function canvasVariance(page) {
  return page.evaluate(() => {
    const c = document.querySelector('#viewer-canvas canvas');
    const t = document.createElement('canvas');
    t.width = c.width; t.height = c.height;
    const ctx = t.getContext('2d');
    ctx.drawImage(c, 0, 0);
    const d = ctx.getImageData(0, 0, t.width, t.height).data;
    let s = 0, s2 = 0;
    const n = d.length / 4;
    for (let i = 0; i < d.length; i += 4) {
      const y = 0.299 * d[i] + 0.587 * d[i + 1] + 0.114 * d[i + 2];
      s += y; s2 += y * y;
    }
    return s2 / n - (s / n) ** 2;
  });
}

for (const dir of dirs) {
  const name = path.basename(dir);
  test(`report of ${name}: loads cleanly, draws the scene, replays and opens clicked grasps`, async () => {
    const { page, problems } = await open(dir);
    assert.deepEqual(problems, [], 'while loading');
    const data = await page.evaluate(() => window.ffReport.data);
    assert.ok(data.replay_order.length > 0, 'no replay in the report');

    // 1. the 3D view is not blank: a uniform canvas has variance 0
    const variance = await canvasVariance(page);
    assert.ok(variance > 50, `3D canvas looks blank (luminance variance ${variance.toFixed(1)})`);
    await page.screenshot({ path: path.join(artifacts, `${name}-loaded.png`), fullPage: true });

    // 2. the first screen leads with the answer: the 3D view, the held and aligned shares and
    // the capture table all within the first 900 px, as the data says; nothing wider than the
    // page, no raw JSON, no number written to more digits than it means
    const first = await page.evaluate(() => {
      const inView = (sel) => {
        const e = document.querySelector(sel);
        if (!e) return null;
        const r = e.getBoundingClientRect();
        return r.top >= 0 && r.bottom <= window.innerHeight + 1;
      };
      const text = (sel) => document.querySelector(sel)?.textContent ?? null;
      return {
        canvas: inView('#viewer-canvas canvas'), aligned: inView('#answer-aligned'), held: inView('#answer-held'),
        capture: inView('#capture-table'), alignedText: text('#answer-aligned b'), heldText: text('#answer-held b'),
        captureRows: document.querySelectorAll('#capture-table tbody tr').length,
        cells: Object.fromEntries([...document.querySelectorAll('#capture-table tbody tr')].map((tr) =>
          [tr.cells[0].textContent, [...tr.cells].slice(1).map((td) => td.textContent)])),
        uncorrected: [...document.querySelectorAll('#uncorrected li')].map((li) => li.textContent),
        scrollWidth: document.documentElement.scrollWidth, clientWidth: document.documentElement.clientWidth,
        body: document.body.innerText,
      };
    });
    assert.equal(first.canvas, true, 'the 3D view is not on the first screen');
    assert.ok(first.scrollWidth <= first.clientWidth, `the page is wider than the window (${first.scrollWidth} > ${first.clientWidth} px)`);
    assert.doesNotMatch(first.body, /\{"|":/, 'raw JSON on the page');
    assert.doesNotMatch(first.body, /\d\.\d{7,}/, 'a number written to more digits than it means');
    const answer = data.answer;
    if (answer.grasps != null) {
      assert.equal(first.aligned, true, 'the aligned share is not on the first screen');
      assert.equal(first.held, true, 'the held share is not on the first screen');
      assert.equal(first.alignedText, `${Math.round(100 * answer.aligned_share)} %`);
      assert.equal(first.heldText, `${Math.round(100 * answer.held_share)} %`);
    }
    if (answer.capture) {
      assert.equal(first.capture, true, 'the capture table is not on the first screen');
      assert.equal(first.captureRows, answer.capture.length, 'one row per TCP axis');
      const not = answer.capture.filter((c) => !c.correctable);
      assert.equal(first.uncorrected.length, not.length, 'every axis the fingers cannot correct is listed with its reason');
      not.forEach((c, k) => assert.ok(first.uncorrected[k].includes(c.reason), `${c.axis}: its reason is not shown`));
    }
    if (answer.measured) {
      // the measured column against the sweeps themselves: the last aligned offset on each side
      for (const ax of data.alignment.axes) {
        const plus = ax.samples.filter((s) => s.offset > 0).sort((a, b) => a.offset - b.offset);
        let reach = 0;
        for (const s of plus) { if (s.outcome !== 'success') break; reach = s.offset; }
        assert.equal(answer.measured[ax.axis].reach_plus, reach, `${ax.axis}: measured reach`);
        const digits = ax.unit === 'deg' ? 1 : 2;
        const sign = reach > 0 ? '\\+' : '';  // a zero reach is written without a sign
        assert.match(first.cells[ax.axis][1], new RegExp(`… ${sign}${reach.toFixed(digits).replace('.', '\\.')} `),
          `${ax.axis}: the page's measured reach`);
      }
    }

    // 3. play advances the replay's frames
    const frame0 = await page.evaluate(() => window.ffReport.viewer.frame);
    await page.click('#play');
    await page.waitForFunction((f0) => window.ffReport.viewer.frame > f0 + 5, frame0, { timeout: 15000 });
    const label = await page.textContent('#frame-label');
    assert.match(label, /frame \d+ of \d+/);
    await page.screenshot({ path: path.join(artifacts, `${name}-playing.png`) });
    await page.click('#play');  // pause

    // 4. clicking a grasp in an alignment plot opens it: every axis with a recorded replay
    if (data.alignment) {
      let clicked = 0;
      for (const ax of data.alignment.axes) {
        const i = ax.samples.findLastIndex((s) => s.replay);  // not the first: a click must pick the point under it
        if (i < 0) continue;
        const s = ax.samples[i];
        // the point's position on the page, from the plot's own scales
        const xy = await page.evaluate(([axis, off, y]) => {
          const u = window.ffReport.plots['align-' + axis];
          u.over.scrollIntoView({ block: 'center' });
          const r = u.over.getBoundingClientRect();
          return [r.left + u.valToPos(off, 'x'), r.top + u.valToPos(y, 'y')];
        }, [ax.axis, s.offset, 50]);
        await page.mouse.move(xy[0], xy[1]);
        await page.mouse.click(xy[0], xy[1]);
        const opened = await page.evaluate(() => window.ffReport.viewer.replayId);
        assert.equal(opened, s.replay, `clicking ${ax.axis} = ${s.offset} opened ${opened}`);
        assert.match(await page.textContent('#selected-grasp'), new RegExp(`${ax.axis} = `));
        assert.match(await page.textContent('#tip-' + ax.axis), new RegExp(s.outcome));
        ++clicked;
      }
      assert.ok(clicked > 0, 'no alignment grasp with a replay to click');
      // a grasp without a replay says how to record one
      for (const ax of data.alignment.axes) {
        const i = ax.samples.findIndex((s) => !s.replay);
        if (i < 0) continue;
        await page.evaluate(([axis, k]) => window.ffReport.openSample(axis, k), [ax.axis, i]);
        assert.match(await page.textContent('#selected-grasp'), /fingerforge report .* --replay /);
        break;
      }
      await page.screenshot({ path: path.join(artifacts, `${name}-clicked.png`), fullPage: true });
    }
    assert.deepEqual(problems, []);
    await page.close();
  });
}
