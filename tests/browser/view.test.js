// niff view in a real browser: headless Chromium (Debian's /usr/bin/chromium, WebGL through
// SwiftShader) driven by puppeteer-core (npm, pinned in .ci/run; it never downloads a browser).
//
//   NODE_PATH=build-browser/node_modules node tests/browser/view.test.js \
//       [--niff build/niff] [--chromium /usr/bin/chromium] [--out DIR] [--size WxH]
//       [--require-render] FILE...
// (--size: niff render's --size; default its default, 640x480)
//
// For each FILE: `niff view FILE -o DIR/NAME.html`, opened from file://, must load with no
// console error and no page error, set document.title to "niff view: FILE" and
// window.niffView.ready, have niffView.errors empty, niffView.nodes equal to the nodes
// `niff pose FILE --json` lists, and niffView.duration_s equal to the export's animation length
// (`niff export --json`: frames.last * seconds_per_frame). Then the page's first frame, in its
// silhouette mode with the camera set from `niff render FILE --json`'s view and
// projection matrices, is taken as a screenshot of its canvas (W x H), and its silhouette
// (white, drawn) and the render's PNG (alpha > 0, drawn) must agree to an intersection over
// union of at least 0.95 (where this niff has no render command, that comparison is left out,
// with a note, unless --require-render makes it a failure). The envelope views and the node
// selection run too, without error. Exit 0 when every FILE passes, 1 otherwise.
'use strict';
const { execFileSync } = require('child_process');
const fs = require('fs');
const os = require('os');
const path = require('path');
const puppeteer = require('puppeteer-core');

const IOU_MIN = 0.95;

function parseArgs(argv) {
  const a = { niff: 'build/niff', chromium: '/usr/bin/chromium', out: null, size: null, requireRender: false, files: [] };
  for (let i = 0; i < argv.length; i++) {
    const k = argv[i];
    if (k === '--niff' || k === '--chromium' || k === '--out' || k === '--size') a[k.slice(2)] = argv[++i];
    else if (k === '--require-render') a.requireRender = true;
    else a.files.push(k);
  }
  if (!a.files.length) throw new Error('usage: view.test.js [--niff N] [--chromium C] [--out DIR] [--size WxH] FILE...');
  return a;
}

function niff(args, bin) {
  return execFileSync(bin, args, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'], maxBuffer: 1 << 28 });
}

// The silhouettes of two PNGs (data URLs), decoded by the browser: `shot` drawn where its
// red channel is over half, `render` where its alpha is not 0. Runs in the page.
async function silhouettes(shot, render) {
  async function pixels(url) {
    const img = new Image();
    img.src = url;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width;
    c.height = img.height;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    return { w: img.width, h: img.height, d: g.getImageData(0, 0, img.width, img.height).data };
  }
  const a = await pixels(shot), b = await pixels(render);
  if (a.w !== b.w || a.h !== b.h) return { error: 'sizes differ: ' + a.w + 'x' + a.h + ' and ' + b.w + 'x' + b.h };
  let both = 0, either = 0, page = 0, rendered = 0;
  for (let i = 0; i < a.w * a.h; i++) {
    const p = a.d[4 * i] > 127, r = b.d[4 * i + 3] > 0;
    page += p;
    rendered += r;
    both += p && r;
    either += p || r;
  }
  return { page, rendered, both, either, iou: either ? both / either : 1 };
}

async function testFile(browser, a, file) {
  const start = Date.now();
  const name = path.basename(file).replace(/\.[^.]*$/, '');
  const html = path.join(a.out, name + '.html'), png = path.join(a.out, name + '.png');
  niff(['view', file, '-o', html], a.niff);
  const nodes = JSON.parse(niff(['pose', file, '--json'], a.niff)).nodes.length;
  const exp = JSON.parse(niff(['export', file, '-o', path.join(a.out, name + '.glb'), '--json'], a.niff));
  const duration = exp.frames.last * exp.seconds_per_frame;
  const size = a.size ? ['--size', a.size] : [];
  const render = a.hasRender ? JSON.parse(niff(['render', file, '-o', png, ...size, '--json'], a.niff)) : null;
  const W = render ? render.image.width : 640, H = render ? render.image.height : 480;

  const problems = [];
  const page = await browser.newPage();
  page.on('console', (m) => { if (m.type() === 'error') problems.push('console error: ' + m.text()); });
  page.on('pageerror', (e) => problems.push('page error: ' + e.message));
  await page.setViewport({ width: Math.max(W, 1000), height: Math.max(H, 700), deviceScaleFactor: 1 });
  await page.goto('file://' + path.resolve(html), { waitUntil: 'load' });
  await page.waitForFunction('window.niffView && (window.niffView.ready || window.niffView.errors.length > 0)',
    { timeout: 120000 });
  const s = await page.evaluate(() => ({
    title: document.title, ready: niffView.ready, nodes: niffView.nodes,
    duration: niffView.duration_s, errors: niffView.errors,
  }));
  if (s.title !== 'niff view: ' + file) problems.push('title ' + JSON.stringify(s.title));
  if (!s.ready) problems.push('not ready');
  if (s.errors.length) problems.push('niffView.errors: ' + s.errors.join('; '));
  if (s.nodes !== nodes) problems.push('nodes ' + s.nodes + ', niff pose --json lists ' + nodes);
  if (!(Math.abs(s.duration - duration) <= 1e-6 * Math.max(1, duration)))
    problems.push('duration_s ' + s.duration + ', the export has ' + duration);

  let iou = null;
  if (s.ready) {
    await page.evaluate(() => niffView.setShading('silhouette'));
    // the other views and a node selection draw without error
    await page.evaluate(() => {
      niffView.setShading('parts');
      niffView.setShading('weights', 0);
      niffView.setShading('material', null);
      if (niffView.nodes > 0) niffView.selectNode(niffView.nodes - 1);
      niffView.selectNode(null);
    });
    if (render) await page.evaluate((w, h, view, proj) => {
      niffView.setSize(w, h);
      niffView.setShading('silhouette');
      niffView.setTime(0);
      niffView.setCamera(view, proj);
    }, W, H, render.camera.view, render.camera.projection);
    if (render) {
      const shot = await page.screenshot({ clip: { x: 0, y: 0, width: W, height: H }, encoding: 'base64' });
      fs.writeFileSync(path.join(a.out, name + '.page.png'), Buffer.from(shot, 'base64'));
      const r = await page.evaluate(silhouettes, 'data:image/png;base64,' + shot,
        'data:image/png;base64,' + fs.readFileSync(png).toString('base64'));
      if (r.error) problems.push(r.error);
      else if (r.rendered === 0) problems.push('niff render drew nothing');
      else if (!(r.iou >= IOU_MIN))
        problems.push('silhouettes: IoU ' + r.iou.toFixed(4) + ' < ' + IOU_MIN + ' (page ' + r.page + ' px, render ' +
          r.rendered + ' px, both ' + r.both + ')');
      iou = r.iou;
    }
    const late = await page.evaluate(() => niffView.errors);
    if (late.length > s.errors.length) problems.push('niffView.errors: ' + late.slice(s.errors.length).join('; '));
  }
  await page.close();
  const facts = 'nodes ' + s.nodes + ', duration_s ' + s.duration.toFixed(4) + ', IoU ' +
    (iou === null ? '-' : iou.toFixed(4)) + ' at ' + W + 'x' + H + ' (' + ((Date.now() - start) / 1000).toFixed(1) + ' s)';
  if (problems.length) console.log('FAIL ' + file + ': ' + facts + '\n  ' + problems.join('\n  '));
  else console.log('ok   ' + file + ': ' + facts);
  return problems.length === 0;
}

async function main() {
  const a = parseArgs(process.argv.slice(2));
  // niff render is another command's (issue 18, section 1): without it only the silhouette
  // comparison is left out, and --require-render makes that a failure
  try {
    niff(['help', 'render'], a.niff);
    a.hasRender = true;
  } catch (e) {
    a.hasRender = false;
    if (a.requireRender) throw new Error(a.niff + ' has no render command (--require-render)');
    console.log('note: ' + a.niff + ' has no render command: the silhouettes are not compared');
  }
  a.out = a.out || fs.mkdtempSync(path.join(os.tmpdir(), 'niff-view-test-'));
  fs.mkdirSync(a.out, { recursive: true });
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'niff-chromium-'));
  const browser = await puppeteer.launch({
    executablePath: a.chromium,
    headless: true,
    userDataDir: profile,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  let failed = 0;
  try {
    console.log('browser: ' + (await browser.version()));
    for (const f of a.files) {
      try {
        if (!(await testFile(browser, a, f))) failed++;
      } catch (e) {
        console.log('FAIL ' + f + ': ' + (e.stderr ? String(e.stderr).trim() : e.message));
        failed++;
      }
    }
  } finally {
    await browser.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
  console.log(a.files.length - failed + ' of ' + a.files.length + ' files passed');
  process.exit(failed ? 1 : 0);
}

main().catch((e) => {
  console.error(e);
  process.exit(1);
});
