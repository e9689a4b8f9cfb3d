// Starts the trial pool's Web Worker: loads its bindings, then its wasm (web/src/bin/worker.rs).
importScripts('./worker.js');
wasm_bindgen({ module_or_path: './worker_bg.wasm' });
