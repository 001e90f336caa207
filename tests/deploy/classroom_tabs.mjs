// A classroom through the proxy, as browser tabs see it: creates a shared session through the
// gateway (node classroom_tabs.mjs GATEWAY_URL [VIEWERS]), opens the presenter's tab and the
// viewers' tabs on the gateway's WebSocket, and waits until every tab has received JPEG frames.
// Prints one JSON line ({session_id, presenter, viewers: [frames...]}); exits non-zero, saying
// why, where a tab gets no frame within 30 s or is closed with an error. Uses the browser tests'
// `ws` package (tests/client/web/browser, installed by npm ci).
import {createRequire} from 'node:module';
import path from 'node:path';
import {fileURLToPath} from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, '..', 'client', 'web', 'browser', 'package.json'));
const WebSocket = require('ws');

const origin = (process.argv[2] || '').replace(/\/$/, '');
const viewerCount = Number(process.argv[3] || 2);
if (!origin.startsWith('http://') || !(viewerCount >= 1)) {
  console.error('usage: node classroom_tabs.mjs http://HOST:PORT [VIEWERS]');
  process.exit(2);
}

const response = await fetch(`${origin}/api/sessions`, {
  method: 'POST',
  body: JSON.stringify({scene: 'hcn-hnc', time: 0.5, image: {width: 160, height: 120}}),
});
if (!response.ok) {
  console.error(`creating the session: HTTP ${response.status} ${await response.text()}`);
  process.exit(1);
}
const created = await response.json();

function openTab(token) {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(`${origin.replace('http', 'ws')}/ws`, {origin});
    ws.frames = 0;
    ws.on('message', (data, isBinary) => {
      if (isBinary && data[0] === 1) ++ws.frames;  // a JPEG frame (client/web/wire.h)
    });
    ws.on('close', (code, reason) => {
      if (code !== 1000 && code !== 1005) ws.failure = `closed ${code}: ${reason}`;
    });
    ws.on('open', () => {
      ws.send(JSON.stringify({client_sequence: 1, attach: {session_id: created.session_id, token}}));
      resolve(ws);
    });
    ws.on('error', reject);
  });
}

const presenter = await openTab(created.presenter_token);
const viewers = [];
for (let i = 0; i < viewerCount; ++i) viewers.push(await openTab(created.viewer_token));
const tabs = [presenter, ...viewers];
const deadline = Date.now() + 30000;
while (tabs.some((t) => t.frames === 0 && !t.failure) && Date.now() < deadline) {
  await new Promise((r) => setTimeout(r, 50));
}
for (const t of tabs) t.close();
console.log(JSON.stringify({session_id: created.session_id, presenter: presenter.frames,
                            viewers: viewers.map((v) => v.frames)}));
const failed = tabs.find((t) => t.failure || t.frames === 0);
if (failed) {
  console.error(failed.failure || 'a tab received no frame within 30 s');
  process.exit(1);
}
