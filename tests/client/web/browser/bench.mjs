// The browser client's benchmark, on loopback with the CPU backend (node bench.mjs [--seconds S]
// [--rounds N] [--viewers 10,50,100]):
//   1. update->pixels latency (p50, p99) and fps in the page at 640x480, against hvcast-client
//      interact's own figures in the same run, the same scripted orbit and update rate,
//      alternating so that both see the same machine;
//   2. the gateway's cost per frame: its CPU time per forwarded frame, and how long a frame
//      waits inside it (server's last byte to the tab's socket);
//   3. how many viewer tabs one gateway feeds: N WebSocket viewers of one shared session whose
//      presenter orbits, and the frames per second each receives against the presenter's.
import {execFile} from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import {promisify} from 'node:util';

import {binary, launchBrowser, openPage, sleep, startGateway, startServer} from './harness.mjs';

const run = promisify(execFile);
const arg = (name, fallback) => {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? process.argv[i + 1] : fallback;
};
const SECONDS = Number(arg('seconds', 10));
const ROUNDS = Number(arg('rounds', 2));
const RATES = arg('update-rates', '60,20').split(',').map(Number);
const VIEWERS = arg('viewers', '10,50,100').split(',').map(Number);
const SIZE = '640x480';

const median = (v) => [...v].sort((a, b) => a - b)[Math.floor((v.length - 1) / 2)];
const cpu = () => {
  const model = (fs.readFileSync('/proc/cpuinfo', 'utf8').match(/model name\s*:\s*(.*)/) || [])[1];
  return `${model ?? os.arch()}, ${os.cpus().length} cores`;
};

async function grpcClient(address, RATE) {
  const {stdout} = await run(binary('hvcast-client'), [
    '--server', address, 'interact', '--size', SIZE, '--seconds', String(SECONDS),
    '--update-rate', String(RATE), '--orbit-deg-per-s', '30']);
  const fps = Number(/([\d.]+) fps/.exec(stdout)[1]);
  const m = /p50 ([\d.]+) ms, p99 ([\d.]+) ms/.exec(stdout);
  return {fps, p50: Number(m[1]), p99: Number(m[2])};
}

async function stats(gateway, reset = false) {
  return (await fetch(`${gateway.url}api/stats${reset ? '?reset_delays=1' : ''}`)).json();
}

async function pageRound(browser, gateway, RATE) {
  const page = await openPage(browser, `${gateway.url}?scene=hcn-hnc&size=${SIZE}&time=0.5`,
                              {width: 700, height: 620});
  await page.waitForFunction(() => window.hvcast?.state.lastFrame, {timeout: 20000});
  await sleep(500);
  const before = await stats(gateway, true);
  const r = await page.evaluate((o) => window.hvcast.benchmark(o), {rate: RATE, seconds: SECONDS});
  const afterStats = await stats(gateway);
  await page.close();
  const frames = afterStats.frames_forwarded - before.frames_forwarded;
  return {fps: r.fps, p50: r.latency_p50_ms, p99: r.latency_p99_ms, decode: r.decode_p50_ms,
          inPageP50: r.in_page_p50_ms, inPageP99: r.in_page_p99_ms,
          cpuPerFrameUs: frames > 0 ? ((afterStats.cpu_seconds - before.cpu_seconds) * 1e6) / frames : 0,
          delayP50: afterStats.frame_delay_p50_ms, delayP99: afterStats.frame_delay_p99_ms};
}

async function viewers(gateway, n) {
  const {default: WebSocket} = await import('ws');
  const created = await (await fetch(`${gateway.url}api/sessions`, {method: 'POST',
    body: JSON.stringify({scene: 'hcn-hnc', time: 0.5, image: {width: 640, height: 480}})})).json();
  const origin = gateway.url.replace(/\/$/, '');
  const open = (token) => new Promise((resolve, reject) => {
    const ws = new WebSocket(`${origin.replace('http', 'ws')}/ws`, {origin});
    ws.frames = 0;
    ws.on('message', (data, isBinary) => { if (isBinary && data[0] === 1) ++ws.frames; });
    ws.on('open', () => {
      ws.send(JSON.stringify({client_sequence: 1,
                              attach: {session_id: created.session_id, token}}));
      resolve(ws);
    });
    ws.on('error', reject);
  });
  const presenter = await open(created.presenter_token);
  const tabs = [];
  for (let i = 0; i < n; ++i) tabs.push(await open(created.viewer_token));
  await sleep(1000);
  let seq = 1;
  const start = Date.now();
  const timer = setInterval(() => presenter.send(JSON.stringify({client_sequence: ++seq,
    camera: {frame_scene: true, azimuth_deg: 20 + (30 * (Date.now() - start)) / 1000,
             elevation_deg: 25}})), 1000 / 30);
  await sleep(1000);
  const before = await stats(gateway);
  const presenterStart = presenter.frames;
  const counts = tabs.map((t) => t.frames);
  await sleep(SECONDS * 1000);
  const perTab = tabs.map((t, i) => (t.frames - counts[i]) / SECONDS);
  const presenterFps = (presenter.frames - presenterStart) / SECONDS;
  const afterStats = await stats(gateway);
  clearInterval(timer);
  for (const t of [presenter, ...tabs]) t.close();
  const frames = afterStats.frames_forwarded - before.frames_forwarded;
  return {n, presenterFps, minFps: Math.min(...perTab), medianFps: median(perTab),
          cpuShare: (afterStats.cpu_seconds - before.cpu_seconds) / SECONDS,
          cpuPerFrameUs: frames ? ((afterStats.cpu_seconds - before.cpu_seconds) * 1e6) / frames : 0,
          dropped: afterStats.frames_dropped - before.frames_dropped};
}

const server = await startServer();
const gateway = await startGateway(server.address);
const browser = await launchBrowser();
try {
  console.log(`hvcast browser benchmark: CPU backend on ${cpu()}; server, gateway and browser ` +
              `on this machine; ${SIZE}, ${SECONDS} s per round, ${ROUNDS} rounds per rate`);
  const fmt = (x) => x.toFixed(1);
  for (const rate of RATES) {
    const client = [], page = [];
    for (let r = 0; r < ROUNDS; ++r) {
      client.push(await grpcClient(server.address, rate));
      page.push(await pageRound(browser, gateway, rate));
    }
    console.log(`\n${rate} updates/s: update -> frame latency, same run (ms; page: drawn into ` +
                'the canvas; in page: message to pixels; gateway: server to tab socket)');
    console.log('round  client fps  p50    p99    | page fps  p50    p99    | in page p50  p99' +
                '    | gateway p50  p99   CPU/frame');
    for (let r = 0; r < ROUNDS; ++r) {
      const c = client[r], p = page[r];
      console.log(`${r + 1}      ${fmt(c.fps).padEnd(10)}  ${fmt(c.p50).padEnd(6)} ` +
                  `${fmt(c.p99).padEnd(6)} | ${fmt(p.fps).padEnd(8)}  ${fmt(p.p50).padEnd(6)} ` +
                  `${fmt(p.p99).padEnd(6)} | ${fmt(p.inPageP50).padEnd(11)}  ` +
                  `${fmt(p.inPageP99).padEnd(6)} | ${p.delayP50.toFixed(2).padEnd(11)}  ` +
                  `${p.delayP99.toFixed(2).padEnd(5)} ${p.cpuPerFrameUs.toFixed(0)} us`);
    }
    const addedP50 = median(page.map((p) => p.p50)) - median(client.map((c) => c.p50));
    const addedP99 = median(page.map((p) => p.p99)) - median(client.map((c) => c.p99));
    console.log(`the page adds (medians of rounds): p50 ${fmt(addedP50)} ms, p99 ` +
                `${fmt(addedP99)} ms (goal: p99 <= 5 ms)`);
  }
  console.log('\nviewer tabs fed by one gateway (one shared session, presenter orbiting at 30 Hz)');
  console.log('viewers  presenter fps  viewer fps min  median  gateway CPU  per frame  dropped');
  for (const n of VIEWERS) {
    const v = await viewers(gateway, n);
    console.log(`${String(n).padEnd(8)} ${fmt(v.presenterFps).padEnd(14)} ${fmt(v.minFps).padEnd(15)} ` +
                `${fmt(v.medianFps).padEnd(7)} ${(100 * v.cpuShare).toFixed(0).padStart(4)} %     ` +
                `${v.cpuPerFrameUs.toFixed(0).padStart(5)} us   ${v.dropped}`);
  }
} finally {
  await browser.close();
  await gateway.stop();
  await server.stop();
}
