// The unit tests' fixtures (viewer/test/fixtures/README.md).
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { gunzipSync, gzipSync } from 'node:zlib';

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

// Taking a trace apart and putting it together again, to make damaged ones (the tests of
// trace_decoder.js). A section is { tag, flags, stored: its gzip member, rawSize }.
export const BLOCK_SECTIONS = ['BLCK', 'POSE', 'SLOT', 'CRIT', 'MAPS', 'GOAL', 'METR'];

export function splitSections(bytes) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const sections = [];
  let at = 16;
  for (let i = view.getUint32(12, true); i > 0; --i) {
    const storedSize = Number(view.getBigUint64(at + 8, true));
    sections.push({
      tag: String.fromCharCode(...bytes.subarray(at, at + 4)),
      flags: view.getUint32(at + 4, true),
      stored: bytes.slice(at + 24, at + 24 + storedSize),
      rawSize: Number(view.getBigUint64(at + 16, true)),
    });
    at += 24 + storedSize;
  }
  return sections;
}

export function joinSections(sections, version = 2) {
  const size = 16 + sections.reduce((sum, s) => sum + 24 + s.stored.length, 0);
  const out = new Uint8Array(size);
  const view = new DataView(out.buffer);
  out.set([0x89, 0x4d, 0x43, 0x53, 0x54, 0x52, 0x43, 0x0a]);
  view.setUint32(8, version, true);
  view.setUint32(12, sections.length, true);
  let at = 16;
  for (const { tag, flags, stored, rawSize } of sections) {
    out.set([...tag].map((c) => c.charCodeAt(0)), at);
    view.setUint32(at + 4, flags, true);
    view.setBigUint64(at + 8, BigInt(stored.length), true);
    view.setBigUint64(at + 16, BigInt(rawSize), true);
    out.set(stored, at + 24);
    at += 24 + stored.length;
  }
  return out;
}

export function rawOf(section) {
  return new Uint8Array(gunzipSync(section.stored));
}

export function withRaw(section, raw) {
  return { ...section, stored: new Uint8Array(gzipSync(raw)), rawSize: raw.length };
}

/** Index of section `tag` of block `block` in a trace written as the format prescribes. */
export function atBlock(block, tag) {
  return 2 + BLOCK_SECTIONS.length * block + BLOCK_SECTIONS.indexOf(tag);
}
