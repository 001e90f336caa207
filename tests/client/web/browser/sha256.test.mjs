// The page's own SHA-256 (for pages on plain http at a LAN address, where crypto.subtle is
// missing) against Node's, on lengths around the padding's edges and a megabyte.
import assert from 'node:assert/strict';
import {createHash, randomBytes} from 'node:crypto';
import {test} from 'node:test';

import {sha256, sha256Hex, sceneNameFor} from '../../../../client/web/page/js/upload.js';

test("the page's SHA-256 is Node's for every length around a block", () => {
  for (const n of [0, 1, 3, 55, 56, 57, 63, 64, 65, 119, 120, 1000, 1 << 20]) {
    const bytes = randomBytes(n);
    const ours = Buffer.from(sha256(new Uint8Array(bytes))).toString('hex');
    assert.equal(ours, createHash('sha256').update(bytes).digest('hex'), `length ${n}`);
  }
});

test('the crypto.subtle path gives the same digest', async () => {
  const bytes = randomBytes(5000);
  assert.equal(await sha256Hex(bytes), createHash('sha256').update(bytes).digest('hex'));
});

test('a made scene is named after the first file, in the letters a scene name takes', () => {
  assert.equal(sceneNameFor([{name: 'W-Start.density.cube.gz'}, {name: 'a far.esp.cube'}]),
               'a-far-upload');
  assert.equal(sceneNameFor([{name: '.hidden'}]), 'upload-upload');
});
