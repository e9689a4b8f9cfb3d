//! The browser entry point: trunk builds this crate into the page.
//!
//! It starts the lab on the canvas `#lab_canvas`, removes the loading message, reports the
//! test hook's status as `data-` attributes on the canvas, and turns a start-up failure or a
//! panic into a readable message on the page. Trials run in a pool of Web Workers (`pool`),
//! and finished ones are kept in the browser's IndexedDB (`shelf`, `idb`), written at once when
//! the page is hidden or closed (`hide`), so a reloaded page can resume its ensemble.

#[cfg(target_arch = "wasm32")]
mod files;
#[cfg(target_arch = "wasm32")]
mod hide;
#[cfg(target_arch = "wasm32")]
mod idb;
#[cfg(target_arch = "wasm32")]
mod pool;
#[cfg(target_arch = "wasm32")]
mod shelf;
#[cfg(target_arch = "wasm32")]
mod web;

#[cfg(target_arch = "wasm32")]
fn main() {
    web::start();
}

/// The desktop app is `cargo run -p app`; this crate only targets the browser.
#[cfg(not(target_arch = "wasm32"))]
fn main() {
    eprintln!(
        "The web crate runs in the browser: use `scripts/serve`, or `cargo run -p app` for the desktop app."
    );
}
