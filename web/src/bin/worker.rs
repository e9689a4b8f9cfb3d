//! The Web Worker of the lab's trial pool (see `web/src/pool.rs`): trunk builds it as a
//! worker (`data-type="worker"` in `index.html`), and the page starts one per pool slot.
//!
//! The page and the worker talk in JSON text: the worker says `app::pool::FromWorker::Ready`
//! once its message handler is in place; it keeps the work of each `ToWorker::Job` it is sent,
//! and answers each trial of a `ToWorker::Run` batch with `FromWorker::Finished` as it ends, or
//! with `FromWorker::Error` for what it cannot do (`app::pool::WorkerState`). Each worker is
//! its own wasm instance of `sim`.

#[cfg(target_arch = "wasm32")]
fn main() {
    use app::pool::{FromWorker, WorkerState};
    use wasm_bindgen::JsCast as _;
    use wasm_bindgen::prelude::{Closure, JsValue};

    console_error_panic_hook::set_once();
    // The worker's wasm memory, for the soak benchmark (as the page's `labWasmMemory`).
    let _ = js_sys::Reflect::set(
        &js_sys::global(),
        &JsValue::from_str("labWasmMemory"),
        &wasm_bindgen::memory(),
    );
    let scope: web_sys::DedicatedWorkerGlobalScope = js_sys::global().unchecked_into();
    let reply = scope.clone();
    let now = {
        let performance = scope.performance();
        move || performance.as_ref().map_or(0.0, web_sys::Performance::now)
    };
    let mut state = WorkerState::default();
    let handler =
        Closure::<dyn FnMut(web_sys::MessageEvent)>::new(move |event: web_sys::MessageEvent| {
            let text = event.data().as_string().unwrap_or_default();
            state.handle(&text, &now, |answer| {
                let _ = reply.post_message(&JsValue::from_str(&answer.to_json()));
            });
        });
    scope.set_onmessage(Some(handler.as_ref().unchecked_ref()));
    handler.forget();
    let _ = scope.post_message(&JsValue::from_str(&FromWorker::Ready.to_json()));
}

/// Only the browser runs workers.
#[cfg(not(target_arch = "wasm32"))]
fn main() {
    eprintln!("The worker runs in the browser, started by the lab's page.");
}
