// The unit tests' fixtures (viewer/test/fixtures/README.md).
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
export const fixtures = join(here, '..', 'fixtures');
export const viewerJs = join(here, '..', '..', 'js');

export function fixtureBytes(name = 'short.trace') {
  return new Uint8Array(readFileSync(join(fixtures, name)));
}

/** The reference reader's state at `seconds` (tools/read_trace.py --at). */
export function expectedAt(seconds) {
  return JSON.parse(readFileSync(join(fixtures, `short-at-${seconds}.json`), 'utf8'));
}
