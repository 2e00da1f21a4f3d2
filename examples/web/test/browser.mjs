// browser.mjs: Debian's chromium, headless, driven by playwright-core; WebGL2 runs on SwiftShader.
import {chromium} from 'playwright-core';

export const CHROMIUM = process.env.NK_CHROMIUM || '/usr/bin/chromium';

// A fresh browser with an empty profile, no network services, software WebGL.
export async function launch() {
  // playwright gives every launch a new empty --user-data-dir of its own (it refuses one passed as a flag).
  const browser = await chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync',
           '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  return {browser, close: () => browser.close()};
}

// Opens `url` in a new page of the given size, collects console errors, page errors and HTTP errors (into
// `errors`, which keeps filling while the page lives), waits for document.title 'ready' (or 'error: ...').
// (Not 'requestfailed': chromium reports net::ERR_ABORTED there for some files three's FileLoader read whole.)
export async function openView(browser, url, {width = 200, height = 200, timeout = 30000} = {}) {
  const page = await browser.newPage({viewport: {width, height}});
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('response', (r) => { if (r.status() >= 400) errors.push(`HTTP ${r.status()}: ${r.url()}`); });
  await page.goto(url);
  await page.waitForFunction(() => document.title === 'ready' || document.title.startsWith('error'), null, {timeout});
  const title = await page.title();
  if (title !== 'ready') errors.push(title);
  // Redraws at once with new state (window.nk.show) and reads the view back as linear floats.
  const show = (params) => page.evaluate((p) => {
    window.nk.show(p);
    return window.nk.readLinear();
  }, params);
  return {page, errors, show};
}
