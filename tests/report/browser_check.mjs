// Renders quadlab HTML reports in headless Chromium (Debian's /usr/bin/chromium, driven by
// playwright-core) and fails on: a blank page, a console error or uncaught exception, a failed
// request, a missing image (an <img> that did not load, an inline <svg> with no size or no drawn
// path, a link to a PNG/CSV file that does not exist), or an element wider than the page — at a
// desktop and a narrow viewport. Saves a full-page screenshot of each report.
//
//   node browser_check.mjs [--screenshots DIR] [--min-figures N] FILE.html...
//   node browser_check.mjs --expect-failures FILE.html=TEXT...
//
// Exit status: 0 all pages pass, 1 a check failed, 77 Chromium is not installed (ctest SKIP).
// With --expect-failures (the checker's own test) every FILE must fail with a message containing
// TEXT, and the exit status is 0 only if each did.
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import path from 'node:path';
import os from 'node:os';
import { pathToFileURL } from 'node:url';

const args = process.argv.slice(2);
let shotDir = null;
let minFigures = 0;
let expectFailures = false;
const files = [];
const expected = new Map();
for (let i = 0; i < args.length; ++i) {
  if (args[i] === '--screenshots') shotDir = args[++i];
  else if (args[i] === '--min-figures') minFigures = Number(args[++i]);
  else if (args[i] === '--expect-failures') expectFailures = true;
  else if (expectFailures && args[i].includes('=')) {
    const k = args[i].indexOf('=');
    files.push(args[i].slice(0, k));
    expected.set(args[i].slice(0, k), args[i].slice(k + 1));
  } else files.push(args[i]);
}
if (files.length === 0) {
  console.error('usage: node browser_check.mjs [--screenshots DIR] [--min-figures N] FILE.html...');
  process.exit(2);
}

const executablePath = process.env.QUADLAB_CHROMIUM || '/usr/bin/chromium';
if (!fs.existsSync(executablePath)) {
  console.log(`SKIP: ${executablePath} not found (scripts/install-deps.sh installs Debian's chromium)`);
  process.exit(77);
}

const viewports = [
  { name: 'desktop', width: 1280, height: 900 },
  { name: 'narrow', width: 480, height: 900 },
];

const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'quadlab-chromium-'));
let failures = 0;
const messages = new Map();  // file → failure messages
function fail(file, vp, what) {
  ++failures;
  if (!messages.has(file)) messages.set(file, []);
  messages.get(file).push(what);
  console.log(`FAIL ${file} [${vp}]: ${what}`);
}

// Fraction of pixels that differ from the most common colour of a PNG screenshot, measured in
// the browser itself (canvas), so no image library is needed.
async function inkFraction(context, png) {
  const page = await context.newPage();
  try {
    await page.setContent('<canvas id="c"></canvas>');
    return await page.evaluate(async (b64) => {
      const img = new Image();
      img.src = 'data:image/png;base64,' + b64;
      await img.decode();
      const c = document.getElementById('c');
      c.width = img.naturalWidth;
      c.height = img.naturalHeight;
      const g = c.getContext('2d');
      g.drawImage(img, 0, 0);
      const d = g.getImageData(0, 0, c.width, c.height).data;
      const counts = new Map();
      for (let i = 0; i < d.length; i += 16) {  // every 4th pixel is enough
        const k = (d[i] << 16) | (d[i + 1] << 8) | d[i + 2];
        counts.set(k, (counts.get(k) || 0) + 1);
      }
      let max = 0, total = 0;
      for (const v of counts.values()) { total += v; if (v > max) max = v; }
      return { ink: 1 - max / total, colors: counts.size };
    }, png.toString('base64'));
  } finally {
    await page.close();
  }
}

let browser;
try {
  browser = await chromium.launchPersistentContext(userDataDir, {
    executablePath,
    headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync'],
    viewport: viewports[0],
  });
  for (const file of files) {
    const abs = path.resolve(file);
    if (!fs.existsSync(abs)) {
      fail(file, '-', 'file does not exist');
      continue;
    }
    for (const vp of viewports) {
      const page = await browser.newPage();
      await page.setViewportSize({ width: vp.width, height: vp.height });
      const problems = [];
      page.on('console', (m) => { if (m.type() === 'error') problems.push(`console error: ${m.text()}`); });
      page.on('pageerror', (e) => problems.push(`uncaught exception: ${e.message}`));
      page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()} (${r.failure()?.errorText})`));
      page.on('request', (r) => {
        const u = r.url();
        if (!u.startsWith('file:') && !u.startsWith('data:') && !u.startsWith('about:')) problems.push(`network request: ${u}`);
      });
      await page.goto(pathToFileURL(abs).href, { waitUntil: 'load', timeout: 60000 });
      const r = await page.evaluate(() => {
        const out = { text: document.body ? document.body.innerText.trim().length : 0 };
        const doc = document.documentElement;
        out.clientWidth = doc.clientWidth;
        out.scrollWidth = doc.scrollWidth;
        out.images = [...document.images].map((im) => ({ src: im.currentSrc || im.src, ok: im.complete && im.naturalWidth > 0 }));
        out.svgs = [...document.querySelectorAll('figure > svg, body > svg, main > svg')].map((s, i) => {
          const b = s.getBoundingClientRect();
          return { i, w: b.width, h: b.height, paths: s.querySelectorAll('path').length,
                   label: s.getAttribute('aria-label') || '' };
        });
        // Elements that stick out of the page, unless a scrolling ancestor contains them.
        const inScroller = (el) => {
          for (let p = el.parentElement; p && p !== document.body; p = p.parentElement) {
            const o = getComputedStyle(p).overflowX;
            if (o === 'auto' || o === 'scroll' || o === 'hidden') return true;
          }
          return false;
        };
        out.wide = [];
        for (const el of document.body.querySelectorAll('*')) {
          const b = el.getBoundingClientRect();
          if (b.width === 0 && b.height === 0) continue;
          if ((b.right > doc.clientWidth + 1 || b.left < -1) && !inScroller(el)) {
            out.wide.push(`<${el.tagName.toLowerCase()}${el.id ? ' id=' + el.id : ''}${el.className && typeof el.className === 'string' ? ' class=' + el.className : ''}> right=${Math.round(b.right)}`);
          }
          if (out.wide.length > 10) break;
        }
        out.links = [...document.querySelectorAll('a[href]')].map((a) => a.getAttribute('href'))
          .filter((h) => !h.startsWith('#'));
        return out;
      });
      for (const p of problems) fail(file, vp.name, p);
      if (r.text < 20) fail(file, vp.name, `blank page (${r.text} characters of text)`);
      if (r.scrollWidth > r.clientWidth + 1) fail(file, vp.name, `page scrolls sideways: content ${r.scrollWidth} px > viewport ${r.clientWidth} px`);
      for (const w of r.wide) fail(file, vp.name, `element wider than the page: ${w}`);
      for (const im of r.images) if (!im.ok) fail(file, vp.name, `image did not load: ${im.src}`);
      for (const s of r.svgs) {
        if (s.w < 50 || s.h < 50) fail(file, vp.name, `figure ${s.i + 1} "${s.label}" is ${s.w}×${s.h} px`);
        if (s.paths < 3) fail(file, vp.name, `figure ${s.i + 1} "${s.label}" draws nothing (${s.paths} paths)`);
      }
      if (r.svgs.length < minFigures) fail(file, vp.name, `${r.svgs.length} figures, expected at least ${minFigures}`);
      for (const href of r.links) {
        if (/^[a-z]+:/i.test(href)) {
          if (!href.startsWith('file:')) fail(file, vp.name, `link leaves the report: ${href}`);
          continue;
        }
        const target = path.resolve(path.dirname(abs), decodeURIComponent(href));
        if (!fs.existsSync(target)) fail(file, vp.name, `broken link: ${href}`);
      }
      const shot = await page.screenshot({ fullPage: true });
      const ink = await inkFraction(browser, shot);
      if (ink.ink < 0.01 || ink.colors < 8) fail(file, vp.name, `screenshot is blank (ink ${ink.ink.toFixed(4)}, ${ink.colors} colours)`);
      if (shotDir) {
        fs.mkdirSync(shotDir, { recursive: true });
        const base = path.basename(path.dirname(abs)) + '_' + path.basename(abs, '.html') + '_' + vp.name + '.png';
        fs.writeFileSync(path.join(shotDir, base), shot);
      }
      console.log(`checked ${file} [${vp.name}]: ${r.svgs.length} figures, ${r.images.length} images, ${r.links.length} links, ` +
                  `width ${r.scrollWidth}/${r.clientWidth} px, ink ${(100 * ink.ink).toFixed(1)} %`);
      await page.close();
    }
  }
} catch (e) {
  ++failures;
  console.log(`FAIL: ${e.stack || e}`);
} finally {
  if (browser) await browser.close();
  fs.rmSync(userDataDir, { recursive: true, force: true });
}
if (expectFailures) {
  let missed = 0;
  for (const [file, text] of expected) {
    const got = (messages.get(file) || []).some((m) => m.includes(text));
    if (!got) ++missed;
    console.log(`${got ? 'detected' : 'MISSED'}: ${file} (expected a failure containing "${text}")`);
  }
  console.log(missed === 0 ? `browser check self-test: ${expected.size} broken pages detected`
                           : `browser check self-test: ${missed} broken pages not detected`);
  process.exit(missed === 0 ? 0 : 1);
}
console.log(failures === 0 ? `browser check: ${files.length} pages passed` : `browser check: ${failures} problems`);
process.exit(failures === 0 ? 0 : 1);
