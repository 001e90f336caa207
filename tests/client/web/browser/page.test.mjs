// The browser client in a real browser, against a real server and gateway on loopback (CPU
// backend). Screenshots go to the artifacts folder (harness.mjs).
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import {after, before, describe, test} from 'node:test';

import {launchBrowser, missingPrerequisite, openPage, repoRoot, screenshot, sleep, startGateway,
        startServer, stopChild} from './harness.mjs';

const missing = await missingPrerequisite();
if (missing) {
  console.log(`SKIP: the browser tests cannot run here: ${missing}`);
  process.exit(77);
}

const SIZE = '320x240';
let server, gateway, browser;

before(async () => {
  server = await startServer();
  gateway = await startGateway(server.address);
  browser = await launchBrowser();
});

after(async () => {
  await browser?.close();
  await gateway?.stop();
  await server?.stop();
});

const waitFor = (page, fn, arg, timeout = 20000) =>
  page.waitForFunction(fn, {timeout, polling: 50}, arg);

// The share of canvas pixels that are not the dark background: the molecule's footprint.
const moleculeShare = (page) => page.evaluate(() => {
  const c = document.getElementById('frame');
  const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  let lit = 0;
  for (let i = 0; i < d.length; i += 4) if (d[i] + d[i + 1] + d[i + 2] > 90) ++lit;
  return lit / (d.length / 4);
});

const canvasPixels = (page) => page.evaluate(() => {
  const c = document.getElementById('frame');
  return Array.from(c.getContext('2d').getImageData(0, 0, c.width, c.height).data);
});

function meanDifference(a, b) {
  let sum = 0;
  for (let i = 0; i < a.length; ++i) sum += Math.abs(a[i] - b[i]);
  return sum / a.length;
}

async function privatePage(query = '') {
  const page = await openPage(browser, `${gateway.url}?scene=hcn-hnc&size=${SIZE}${query}`);
  await waitFor(page, () => window.hvcast?.state.lastFrame && window.hvcast.state.role);
  return page;
}

describe('the browser client', () => {
  test('the page shows the molecule, its legend and its name', async () => {
    const page = await privatePage();
    await waitFor(page, () => window.hvcast.state.lastFrame.quality === 'FINAL');
    await sleep(200);
    await screenshot(page, 'molecule');
    const share = await moleculeShare(page);
    assert.ok(share > 0.03 && share < 0.9, `the molecule covers ${share} of the view`);
    assert.equal(await page.$eval('#scene-name', (e) => e.textContent), 'hcn-hnc');
    assert.match(await page.$eval('#legend-title', (e) => e.textContent), /hartree\/e/);
    assert.equal(await page.$eval('#legend', (e) => e.hidden), false);
    assert.equal(await page.$eval('#role', (e) => e.textContent), 'private');
    assert.deepEqual(page.pageErrors, []);
    await page.close();
  });

  test('a drag changes the picture', async () => {
    const page = await privatePage();
    await waitFor(page, () => window.hvcast.state.lastFrame.quality === 'FINAL');
    await sleep(150);
    const before = await canvasPixels(page);
    const seqBefore = await page.evaluate(() => Number(window.hvcast.state.lastUpdateSeen));
    const box = await (await page.$('#frame')).boundingBox();
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width / 2 + 160, box.y + box.height / 2 + 30, {steps: 12});
    await page.mouse.up();
    await waitFor(page, (s) => window.hvcast.state.lastUpdateSeen > s &&
                               window.hvcast.state.lastFrame.quality === 'FINAL', seqBefore);
    await sleep(150);
    await screenshot(page, 'after-drag');
    const change = meanDifference(before, await canvasPixels(page));
    assert.ok(change > 2, `the picture changed by ${change} grey levels on average`);
    const perf = await page.evaluate(() => window.hvcast.summary());
    assert.ok(perf.latency_p50_ms > 0, 'the page measured its update-to-frame latency');
    await page.close();
  });

  test('the time slider moves the pitch', async () => {
    const page = await privatePage();
    await page.click('#sound');  // a user gesture: the AudioContext may start
    await waitFor(page, () => window.hvcast.state.lastAudio && window.hvcast.audio.timeline.length > 5);
    const start = await page.evaluate(() => window.hvcast.state.lastAudio);
    assert.equal(start.probe, 'nc-bond');
    await page.$eval('#time', (slider) => {
      slider.value = '0.9';
      slider.dispatchEvent(new Event('input'));
    });
    await waitFor(page, () => (window.hvcast.state.lastAudio.scene_time ?? 0) > 0.85);
    const moved = await page.evaluate(() => window.hvcast.state.lastAudio);
    await waitFor(page, () => window.hvcast.state.lastFrame.scene_time > 0.85);
    await screenshot(page, 'time-0.9-sound-on');
    assert.ok(Math.abs(moved.length_bohr - start.length_bohr) > 0.01,
              `N-C length ${start.length_bohr} -> ${moved.length_bohr} bohr`);
    assert.ok(Math.abs(moved.pitch_hz - start.pitch_hz) > 1,
              `pitch ${start.pitch_hz} -> ${moved.pitch_hz} Hz`);
    assert.match(await page.$eval('#probe-info', (e) => e.textContent), /nc-bond: .* Hz/);
    await page.close();
  });

  test('a one-finger drag on a touch screen orbits too', async () => {
    const page = await browser.newPage();
    await page.setViewport({width: 800, height: 640, hasTouch: true, isMobile: true});
    await page.goto(`${gateway.url}?scene=hcn-hnc&size=${SIZE}`);
    await waitFor(page, () => window.hvcast?.state.lastFrame && window.hvcast.state.role);
    const azimuth = await page.evaluate(() => window.hvcast.state.orbit.azimuth);
    const box = await (await page.$('#frame')).boundingBox();
    const x = box.x + box.width / 2, y = box.y + box.height / 2;
    await page.touchscreen.touchStart(x, y);
    for (let i = 1; i <= 8; ++i) await page.touchscreen.touchMove(x + 15 * i, y);
    await page.touchscreen.touchEnd();
    await waitFor(page, (a) => Math.abs(window.hvcast.state.orbit.azimuth - a) > 10, azimuth);
    await page.close();
  });

  test('the sound stays in step with the picture while playing', async () => {
    const page = await privatePage();
    await page.click('#sound');
    await page.click('#play');
    await sleep(2500);
    const s = await page.evaluate(() => ({heard: window.hvcast.audio.sceneTimeHeard(),
                                         offset: window.hvcast.summary().sound_offset_p50_ms}));
    assert.ok(s.heard !== null, 'sound plays');
    // The median over the frames drawn while playing, each measured as it was drawn.
    assert.ok(s.offset !== null, 'frames were drawn while the sound played');
    const offsetS = Math.abs(s.offset) / 1000;
    assert.ok(offsetS < 0.25, `sound ${offsetS.toFixed(3)} s of wall clock from the picture`);
    assert.match(await page.$eval('#perf', (e) => e.textContent), /ms from picture/);
    await page.click('#play');
    await page.close();
  });

  test('a browser without WebCodecs is told there is no sound', async () => {
    const page = await browser.newPage();
    await page.evaluateOnNewDocument(() => { delete window.AudioDecoder; });
    await page.goto(`${gateway.url}?scene=hcn-hnc&size=${SIZE}`);
    await waitFor(page, () => window.hvcast?.state.lastFrame);
    assert.match(await page.$eval('#audio-support', (e) => e.textContent), /no WebCodecs/);
    await page.click('#sound');
    await waitFor(page, () => !document.getElementById('banner').hidden);
    assert.equal(await page.evaluate(() => window.hvcast.state.sound), false);
    await page.close();
  });

  test('a viewer tab sees the presenter\'s frames and hears the presenter\'s probe', async () => {
    const presenter = await privatePage();
    await presenter.click('#share');
    await waitFor(presenter, () => document.getElementById('viewer-link').value &&
                                   window.hvcast.state.role === 'presenter');
    const viewerLink = await presenter.$eval('#viewer-link', (e) => e.value);
    await presenter.click('#share-dialog button');
    const viewer = await openPage(browser, viewerLink);
    await waitFor(viewer, () => window.hvcast?.state.role === 'viewer' && window.hvcast.state.lastFrame);
    await presenter.bringToFront();  // a background tab gets no animation frames: no clicks
    await presenter.click('#sound');
    await presenter.$eval('#time', (slider) => {
      slider.value = '0.6';
      slider.dispatchEvent(new Event('input'));
    });
    await waitFor(viewer, () => Math.abs(window.hvcast.state.lastFrame.scene_time - 0.6) < 1e-6);
    await waitFor(viewer, () => window.hvcast.state.lastAudio?.probe === 'nc-bond');
    await screenshot(presenter, 'presenter');
    await screenshot(viewer, 'viewer');
    assert.equal(await viewer.$eval('#time', (e) => e.disabled), true, 'a viewer does not drive');
    assert.equal(await viewer.$eval('#role', (e) => e.textContent), 'viewer');
    await viewer.close();
    await presenter.close();
  });

  test('a bad token shows an error and does not retry', async () => {
    const r = await fetch(`${gateway.url}api/sessions`, {method: 'POST',
                                                         body: '{"scene": "hcn-hnc"}'});
    const tokens = await r.json();
    const page = await openPage(browser,
      `${gateway.url}?scene=hcn-hnc&session=${tokens.session_id}&token=not-the-token`);
    await waitFor(page, () => window.hvcast?.state.closed);
    await sleep(300);
    const banner = await page.$eval('#banner', (e) => ({text: e.textContent, hidden: e.hidden}));
    await screenshot(page, 'bad-token');
    assert.equal(banner.hidden, false);
    assert.match(banner.text, /PERMISSION_DENIED/);
    assert.match(banner.text, /token/);
    assert.equal(await page.evaluate(() => window.hvcast.state.closed.permanent), true);
    await page.close();
  });

  const uploads = path.join(repoRoot, 'tests', 'data', 'uploads');

  test('files chosen with "open files" become a scene on screen, with its guesses', async () => {
    const page = await privatePage();
    const dir = path.join(uploads, 'psi4-water');
    const files = fs.readdirSync(dir).filter((f) => /\.(cube\.gz|xyz)$/.test(f))
      .map((f) => path.join(dir, f));
    const input = await page.$('#file-input');
    const navigated = page.waitForNavigation({timeout: 60000});
    await input.uploadFile(...files);
    await navigated;
    await waitFor(page, () => window.hvcast?.state.lastFrame && window.hvcast.made, undefined,
                  30000);
    assert.equal(await page.$eval('#scene-name', (e) => e.textContent), 'a-far-upload');
    const made = await page.evaluate(() => window.hvcast.made);
    assert.ok(made.guesses.some((g) => /path\.xyz/.test(g)), made.guesses.join('\n'));
    assert.equal(await page.$eval('#made-dialog', (e) => e.open), true);
    assert.ok((await page.$$eval('#made-guesses li', (l) => l.length)) >= 10);
    await screenshot(page, 'made-scene-guesses');
    await page.$eval('#made-dialog', (e) => e.close());
    await waitFor(page, () => window.hvcast.state.lastFrame.quality === 'FINAL');
    await sleep(200);
    await screenshot(page, 'made-scene');
    const share = await moleculeShare(page);
    assert.ok(share > 0.03, `the made scene's molecule covers ${share} of the view`);
    const picked = await page.$$eval('#scene-picker option', (o) => o.map((x) => x.value));
    assert.ok(picked.includes('a-far-upload') && picked.includes('hcn-hnc'), picked.join(','));
    assert.deepEqual(page.pageErrors, []);
    await page.close();
  });

  test('a file dropped on the view is uploaded and shown; a bad one is named', async () => {
    const page = await privatePage();
    const cube = fs.readFileSync(path.join(uploads, 'nwchem-hf', 'hf-total.cube'), 'latin1');
    const drop = (name, text) => page.evaluate((n, t) => {
      const bytes = Uint8Array.from(t, (c) => c.charCodeAt(0));
      const dt = new DataTransfer();
      dt.items.add(new File([bytes], n));
      document.getElementById('view').dispatchEvent(
        new DragEvent('drop', {dataTransfer: dt, bubbles: true, cancelable: true}));
    }, name, text);
    await drop('notes.txt', 'not a cube\n');
    await waitFor(page, () => /open files:/.test(document.getElementById('banner').textContent));
    assert.match(await page.$eval('#banner', (e) => e.textContent), /notes\.txt/);
    const navigated = page.waitForNavigation({timeout: 60000});
    await drop('hf-total.cube', cube);
    await navigated;
    await waitFor(page, () => window.hvcast?.state.lastFrame && window.hvcast.made, undefined,
                  30000);
    assert.equal(await page.$eval('#scene-name', (e) => e.textContent), 'hf-total-upload');
    assert.ok((await page.evaluate(() => window.hvcast.made.guesses)).some((g) => /no ESP/.test(g)));
    await page.close();
  });

  test('killing the gateway and starting it again reconnects', async () => {
    const page = await privatePage();
    const framesBefore = await page.evaluate(() => window.hvcast.perf.framesDrawn);
    await stopChild(gateway.child, 'SIGKILL');
    await waitFor(page, () => /reconnecting/.test(document.getElementById('banner').textContent));
    await screenshot(page, 'gateway-down');
    gateway = await startGateway(server.address, `127.0.0.1:${gateway.port}`);
    await waitFor(page, (n) => window.hvcast.perf.framesDrawn > n &&
                               window.hvcast.state.role === 'private' &&
                               document.getElementById('banner').hidden, framesBefore, 30000);
    await screenshot(page, 'reconnected');
    await page.close();
  });

  test('restarting the server reconnects too', async () => {
    const page = await privatePage();
    const framesBefore = await page.evaluate(() => window.hvcast.perf.framesDrawn);
    const port = server.address.split(':')[1];
    await server.stop();
    await waitFor(page, () => /reconnecting/.test(document.getElementById('banner').textContent));
    await screenshot(page, 'server-down');
    server = await startServer(['--listen', `127.0.0.1:${port}`]);
    await waitFor(page, (n) => window.hvcast.perf.framesDrawn > n &&
                               window.hvcast.state.role === 'private', framesBefore, 30000);
    await page.close();
  });
});
