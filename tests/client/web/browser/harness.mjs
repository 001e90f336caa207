// Starts what the browser tests and benchmarks need, for real, on loopback: hvcast-server on the
// CPU backend, hvcast-web in front of it, and Debian's Chromium (puppeteer-core; no download).
import {spawn} from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import {fileURLToPath} from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
export const repoRoot = path.resolve(here, '../../../..');
export const binDir = process.env.HVCAST_BIN_DIR || path.join(repoRoot, 'build');
export const chromiumPath = process.env.HVCAST_CHROMIUM || '/usr/bin/chromium';
export const artifactsDir = process.env.HVCAST_ARTIFACTS ||
  path.join(binDir, 'test-artifacts', 'browser');

export function binary(name) {
  for (const p of [path.join(binDir, name), path.join(binDir, 'server', name),
                   path.join(binDir, 'client', name), path.join(binDir, 'client', 'web', name)]) {
    if (fs.existsSync(p)) return p;
  }
  throw new Error(`${name} not found under ${binDir} (set HVCAST_BIN_DIR)`);
}

// Why these tests cannot run here, or null.
export async function missingPrerequisite() {
  if (!fs.existsSync(chromiumPath)) return `no browser at ${chromiumPath} (apt-get install chromium)`;
  try {
    await import('puppeteer-core');
  } catch {
    return 'puppeteer-core is not installed (npm ci in tests/client/web/browser)';
  }
  return null;
}

// Spawns a program and resolves once a line of its output matches `ready` (the match returned).
function startProcess(file, args, ready, label) {
  return new Promise((resolve, reject) => {
    const child = spawn(file, args, {stdio: ['ignore', 'pipe', 'pipe']});
    let output = '';
    const timer = setTimeout(() => {
      child.kill('SIGKILL');
      reject(new Error(`${label} did not start in 20 s:\n${output}`));
    }, 20000);
    const watch = (chunk) => {
      output += chunk.toString();
      const m = ready.exec(output);
      if (m && timer) {
        clearTimeout(timer);
        resolve({child, match: m, output: () => output});
      }
    };
    child.stdout.on('data', watch);
    child.stderr.on('data', watch);
    child.on('exit', (code) => {
      clearTimeout(timer);
      reject(new Error(`${label} exited (${code}):\n${output}`));
    });
  });
}

export async function startServer(extra = []) {
  const {child, match} = await startProcess(
    binary('hvcast-server'),
    ['--listen', '127.0.0.1:0', '--backend', 'cpu', ...extra], /\(port (\d+)\)/, 'hvcast-server');
  child.removeAllListeners('exit');
  return {child, address: `127.0.0.1:${match[1]}`, stop: () => stopChild(child)};
}

export async function startGateway(serverAddress, listen = '127.0.0.1:0', extra = []) {
  const {child, match, output} = await startProcess(
    binary('hvcast-web'), ['--server', serverAddress, '--listen', listen, ...extra],
    /serving (http:\/\/[^/]+\/)/, 'hvcast-web');
  child.removeAllListeners('exit');
  // HVCAST_DEBUG_GATEWAY=1: say how the gateway ended, with its last output (a crash's trace).
  child.on('exit', (code, signal) => {
    if (process.env.HVCAST_DEBUG_GATEWAY) {
      console.log(`DEBUG hvcast-web exited ${code} ${signal}: ${output().slice(-3000)}`);
    }
  });
  const url = match[1];
  return {child, url, port: Number(new URL(url).port), stop: () => stopChild(child)};
}

export function stopChild(child, signal = 'SIGTERM') {
  return new Promise((resolve) => {
    if (child.exitCode !== null || child.signalCode !== null) { resolve(); return; }
    child.once('exit', () => resolve());
    child.kill(signal);
  });
}

export async function launchBrowser() {
  const {default: puppeteer} = await import('puppeteer-core');
  return puppeteer.launch({
    executablePath: chromiumPath, headless: true, protocolTimeout: 60000,
    args: ['--no-sandbox', '--autoplay-policy=no-user-gesture-required',
           '--disable-background-timer-throttling', '--disable-renderer-backgrounding'],
  });
}

export async function openPage(browser, url, {width = 800, height = 640} = {}) {
  const page = await browser.newPage();
  page.pageErrors = [];
  page.on('pageerror', (e) => page.pageErrors.push(e.message));
  await page.setViewport({width, height});
  await page.goto(url);
  return page;
}

export async function screenshot(page, name) {
  fs.mkdirSync(artifactsDir, {recursive: true});
  const file = path.join(artifactsDir, `${name}.png`);
  await page.screenshot({path: file});
  return file;
}

export const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));
