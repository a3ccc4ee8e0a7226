// Renders one view of a viewer page to PNG in headless Chromium (`mcswarm view --png` runs this):
//   node render_png.mjs --page page.html --fragment '#t=600' --out frame.png [--chromium PATH]
import { pathToFileURL } from 'node:url';
import { parseArgs } from 'node:util';
import { nextFrames, openBrowser, openViewer } from './browser.mjs';

const { values } = parseArgs({
  options: { page: { type: 'string' }, fragment: { type: 'string', default: '' }, out: { type: 'string' }, chromium: { type: 'string' } },
});
if (!values.page || !values.out) {
  console.error('usage: render_png.mjs --page PAGE.html --fragment "#t=T" --out FRAME.png [--chromium PATH]');
  process.exit(2);
}

let browser;
try {
  browser = await openBrowser(values.chromium ? { executablePath: values.chromium } : {});
  const { page, problems } = await openViewer(browser.context, pathToFileURL(values.page).href + values.fragment);
  if (problems.length) throw new Error(problems.join('\n'));
  await nextFrames(page);
  const viewer = await page.$('#viewer');
  await viewer.screenshot({ path: values.out });
} catch (error) {
  console.error(`render_png.mjs: ${error.message}`);
  process.exitCode = 1;
} finally {
  if (browser) await browser.close();
}
