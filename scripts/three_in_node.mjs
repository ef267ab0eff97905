// three.js's GLTFLoader run headless in Node, for the scripts and tests that
// load converted files with it (scripts/load_in_js_loaders.mjs,
// tests/js/wasm_loader_check.mjs).
import { readFileSync } from 'node:fs';
import path from 'node:path';

// Browser globals three.js uses: `self` (for URL) and ProgressEvent (FileLoader).
export function installBrowserGlobals() {
  globalThis.self ??= globalThis;
  globalThis.ProgressEvent ??= class ProgressEvent extends Event {
    constructor(type, init = {}) {
      super(type);
      Object.assign(this, init);
    }
  };
}

// A LoadingManager that hands files next to `file` to three.js as data: URIs
// (Node's fetch reads no file: URLs), calling onFile(url) for each.
export function fileLoadingManager(three, file, onFile = () => {}) {
  const manager = new three.LoadingManager();
  const directory = path.dirname(path.resolve(file));
  manager.setURLModifier((url) => {
    if (url.startsWith('data:') || url.startsWith('blob:')) return url;
    onFile(url);
    const bytes = readFileSync(path.join(directory, decodeURIComponent(url)));
    return 'data:application/octet-stream;base64,' + bytes.toString('base64');
  });
  return manager;
}
