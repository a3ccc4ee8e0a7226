// Starting Debian's Chromium headless through playwright-core, as the viewer's tests and
// `mcswarm view --png` do: no browser download, no network, a fresh profile every time.
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

export const CHROMIUM_FLAGS = [
  '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
];

/** Opens a browser context with a fresh profile; close() also removes the profile. */
export async function openBrowser({ executablePath = process.env.MCSWARM_CHROMIUM || '/usr/bin/chromium', viewport = { width: 1400, height: 1000 } } = {}) {
  let playwright;
  try {
    playwright = await import('playwright-core');
  } catch {
    throw new Error('the npm package playwright-core is missing: run scripts/ensure-viewer-deps.sh');
  }
  const profile = mkdtempSync(join(tmpdir(), 'mcswarm-chromium-'));
  const context = await playwright.chromium.launchPersistentContext(profile, {
    executablePath,
    headless: true,
    args: CHROMIUM_FLAGS,
    viewport,
  });
  return {
    context,
    async close() {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

/** Opens `url` in a new page and waits until the viewer says it is ready (or failed). */
export async function openViewer(context, url, { timeout = 30000 } = {}) {
  const page = await context.newPage();
  const problems = [];
  page.on('console', (message) => {
    if (message.type() === 'error') problems.push(`console error: ${message.text()}`);
  });
  page.on('pageerror', (error) => problems.push(`page error: ${error.message}`));
  await page.goto(url);
  await page.waitForFunction(() => window.mcswarmViewer && (window.mcswarmViewer.ready || window.mcswarmViewer.error), null, { timeout });
  const error = await page.evaluate(() => window.mcswarmViewer.error);
  if (error) problems.push(`viewer error: ${error}`);
  return { page, problems };
}

/** Resolves after the page has drawn two more animation frames. */
export function nextFrames(page) {
  return page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve))));
}
