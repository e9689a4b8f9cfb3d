// The lab's service worker: after the first visit the lab opens, and runs, with no network.
//
// Network first: a page that reaches its server gets the newest build and keeps a copy of
// every file of its own that it fetched; a page that cannot gets the copies. On install it
// fetches the page and the files the page names (trunk hashes their names), and the trial
// worker's files (fixed names), so that one visit is enough.
const CACHE = 'active-collisions-lab';

// Same-origin files named in the page: scripts, styles, the wasm, the manifest and the icon.
function named(html) {
  const found = [...html.matchAll(/(?:href|src)="([^"]+)"|from '([^']+)'|module_or_path: '([^']+)'/g)]
    .map((m) => m[1] ?? m[2] ?? m[3]);
  return found.filter((u) => new URL(u, self.location.href).origin === self.location.origin);
}

self.addEventListener('install', (event) => {
  event.waitUntil((async () => {
    const cache = await caches.open(CACHE);
    const page = await fetch('./', { cache: 'no-cache' });
    const html = await page.clone().text();
    await cache.put('./', page);
    const files = ['./worker_loader.js', './worker.js', './worker_bg.wasm', ...named(html)];
    await cache.addAll([...new Set(files)]);
    await self.skipWaiting();
  })());
});

self.addEventListener('activate', (event) => event.waitUntil(self.clients.claim()));

self.addEventListener('fetch', (event) => {
  const request = event.request;
  if (request.method !== 'GET' || new URL(request.url).origin !== self.location.origin) {
    return;
  }
  // Every address of the page (its query holds the set-up) is one entry: the page.
  const key = request.mode === 'navigate' ? './' : request;
  event.respondWith((async () => {
    const cache = await caches.open(CACHE);
    try {
      const response = await fetch(request);
      if (response.ok && response.status === 200) {
        await cache.put(key, response.clone());
      }
      return response;
    } catch (offline) {
      const kept = await cache.match(key);
      if (kept) {
        return kept;
      }
      throw offline;
    }
  })());
});
