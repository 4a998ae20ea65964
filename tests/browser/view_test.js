// The viewer in headless Chromium: node view_test.js VIEW.html OUT_DIR T0,T1,T2
// The page must load with no console error, draw a canvas that is not blank,
// advance its time after play and move the skeleton's pixels; screenshots at
// the three run times (s from the first sample) go to OUT_DIR/view_N.png.
'use strict';
const path = require('path');
const puppeteer = require('puppeteer-core');

function fail(msg) { console.error(`view_test: ${msg}`); process.exit(1); }

// Pixel statistics of a PNG (a screenshot), computed in the page from the image.
async function stats(page, png, other) {
  return page.evaluate(async (a, b) => {
    const load = async (b64) => {
      const img = new Image();
      img.src = `data:image/png;base64,${b64}`;
      await img.decode();
      const c = document.createElement('canvas');
      c.width = img.width, c.height = img.height;
      const g = c.getContext('2d');
      g.drawImage(img, 0, 0);
      return g.getImageData(0, 0, c.width, c.height).data;
    };
    const p = await load(a), q = b ? await load(b) : null;
    const bg = [p[0], p[1], p[2]];
    let off = 0, moved = 0;
    const colours = new Set();
    for (let i = 0; i < p.length; i += 4) {
      if (Math.abs(p[i] - bg[0]) + Math.abs(p[i + 1] - bg[1]) + Math.abs(p[i + 2] - bg[2]) > 30) off++;
      colours.add((p[i] >> 3) << 10 | (p[i + 1] >> 3) << 5 | (p[i + 2] >> 3));
      if (q && Math.abs(p[i] - q[i]) + Math.abs(p[i + 1] - q[i + 1]) + Math.abs(p[i + 2] - q[i + 2]) > 30) moved++;
    }
    const n = p.length / 4;
    return { off: off / n, colours: colours.size, moved: moved / n };
  }, png, other || null);
}

async function main() {
  const [html, outDir, instants] = process.argv.slice(2);
  if (!html || !outDir || !instants) fail('usage: node view_test.js VIEW.html OUT_DIR T0,T1,T2');
  const browser = await puppeteer.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
           '--disable-gpu-sandbox', '--window-size=960,600'],
    defaultViewport: { width: 960, height: 600 },
  });
  const errors = [];
  try {
    const page = await browser.newPage();
    page.on('console', (m) => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
    page.on('pageerror', (e) => errors.push(`page: ${e.message}`));
    page.on('requestfailed', (r) => errors.push(`request failed: ${r.url().slice(0, 80)}`));
    page.on('request', (r) => {
      if (!/^(file|data|blob):/.test(r.url())) errors.push(`network request: ${r.url()}`);
    });
    await page.goto(`file://${path.resolve(html)}`, { waitUntil: 'load' });
    await page.waitForFunction(() => window.msynViewer && window.msynViewer.ready &&
                                     window.msynViewer.frames > 2, { timeout: 30000 });
    const duration = await page.evaluate(() => window.msynViewer.duration);
    const canvas = await page.$('canvas');
    const shot = async () => canvas.screenshot({ encoding: 'base64' });
    // Not blank: at least 2% of the pixels differ from the background, many colours.
    await page.evaluate(() => window.msynViewer.setTime(0));
    await page.waitForFunction((f) => window.msynViewer.frames > f, {}, await page.evaluate(() => window.msynViewer.frames));
    const first = await shot();
    const s0 = await stats(page, first);
    console.log(`view_test: canvas at t=0: ${(100 * s0.off).toFixed(1)}% non-background, ${s0.colours} colours`);
    if (s0.off < 0.02 || s0.colours < 50) fail('the canvas is blank');
    // Play: time advances, pixels move.
    // (0.6 s of play: well inside the shortest run, so the loop does not wrap to 0)
    await page.click('#play');
    await new Promise((r) => setTimeout(r, 600));
    await page.click('#play');
    const t1 = await page.evaluate(() => window.msynViewer.time);
    const f1 = await page.evaluate(() => window.msynViewer.frames);
    await page.waitForFunction((n) => window.msynViewer.frames > n + 1, {}, f1);
    const second = await shot();
    const s1 = await stats(page, second, first);
    console.log(`view_test: after 0.6 s of play: t = ${t1.toFixed(2)} s of ${duration.toFixed(2)}, ` +
                `${(100 * s1.moved).toFixed(2)}% of the pixels changed`);
    if (!(t1 > 0.1)) fail(`the time did not advance after play (t = ${t1})`);
    if (s1.moved < 0.002) fail('no pixels moved after play');
    const readout = await page.$eval('#readout', (e) => e.textContent);
    const nFlex = await page.evaluate(() => window.msynViewer.n_flexion);
    if (!/^t = \d/.test(readout) || (nFlex && !/shoulder.*elbow.*wrist/s.test(readout)))
      fail(`readout without the time and the flexion angles: ${readout}`);
    // The three screenshots (whole page: canvas, readout and controls).
    const times = instants.split(',').map(Number);
    for (let k = 0; k < times.length; k++) {
      await page.evaluate((t) => window.msynViewer.setTime(t), Math.min(times[k], duration));
      const f = await page.evaluate(() => window.msynViewer.frames);
      await page.waitForFunction((n) => window.msynViewer.frames > n + 1, {}, f);
      await page.screenshot({ path: path.join(outDir, `view_${k}.png`) });
    }
    console.log(`view_test: wrote ${times.length} screenshots to ${outDir}`);
  } finally {
    await browser.close();
  }
  if (errors.length) fail(`errors in the page:\n  ${errors.join('\n  ')}`);
  console.log('view_test: no console errors, no network requests');
}
main().catch((e) => fail(e.stack || String(e)));
