// The viewer's modules keep the rules `mcswarm view` relies on to join them into one script
// (apps/mcswarm/viewer_page.cpp): imports are single-line named imports of an earlier module, the
// only exports are function, const and class declarations, and no two modules declare the same
// top-level name (they share one scope on the page).
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { test } from 'node:test';
import { viewerJs } from './fixtures.mjs';

const ORDER = ['trace_decoder', 'timeline', 'maps', 'render', 'app']; // cmake/viewer_assets.cmake

test('modules follow the joining rules', () => {
  const declared = new Map();
  ORDER.forEach((name, position) => {
    const lines = readFileSync(join(viewerJs, `${name}.js`), 'utf8').split('\n');
    for (const line of lines) {
      if (line.startsWith('import ')) {
        const m = /^import \{ [\w, ]+ \} from '\.\/(\w+)\.js';$/.exec(line);
        assert.ok(m, `${name}.js: unsupported import: ${line}`);
        assert.ok(ORDER.indexOf(m[1]) >= 0 && ORDER.indexOf(m[1]) < position, `${name}.js imports ${m[1]}, which is not an earlier module`);
      }
      if (line.startsWith('export ')) assert.match(line, /^export (async function|function|const|class) /, `${name}.js: ${line}`);
      const top = /^(?:export )?(?:async function|function|const|let|class) (\w+)/.exec(line);
      if (top) {
        assert.ok(!declared.has(top[1]), `${top[1]} is declared in ${declared.get(top[1])}.js and ${name}.js`);
        declared.set(top[1], name);
      }
      assert.ok(!/<\/script/i.test(line), `${name}.js contains </script`);
    }
  });
});
