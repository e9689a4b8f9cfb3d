//! Browser glue: start-up, the status hook and the error overlay.

use eframe::wasm_bindgen::JsCast as _;

/// The canvas id in `index.html`.
const CANVAS_ID: &str = "lab_canvas";

fn document() -> Option<web_sys::Document> {
    web_sys::window()?.document()
}

/// Shows `message` in the page's error box, so a failure is never a blank page.
fn show_error(message: &str) {
    let Some(doc) = document() else {
        return;
    };
    if let Some(loading) = doc.get_element_by_id("loading") {
        loading.remove();
    }
    if let Some(error) = doc.get_element_by_id("error") {
        error.set_text_content(Some(message));
        let _ = error.set_attribute("style", "display: block");
    }
    if let Some(canvas) = doc.get_element_by_id(CANVAS_ID) {
        let _ = canvas.set_attribute("data-error", message);
    }
}

/// Sets `data-<key>="<value>"` on the canvas: the documented test and status hook.
fn set_status(key: &str, value: &str) {
    if let Some(canvas) = document().and_then(|d| d.get_element_by_id(CANVAS_ID)) {
        let _ = canvas.set_attribute(&format!("data-{key}"), value);
    }
}

/// Publishes this wasm instance's memory as the global `labWasmMemory` (the soak benchmark
/// reads its size; see docs/links-and-hooks.md). The page and each worker have their own.
fn expose_memory() {
    let _ = js_sys::Reflect::set(
        &js_sys::global(),
        &wasm_bindgen::JsValue::from_str("labWasmMemory"),
        &wasm_bindgen::memory(),
    );
}

/// Offers `bytes` to the user as the download `name`.
fn download(name: &str, bytes: &[u8], mime: &str) -> Result<String, String> {
    let fail = |e: wasm_bindgen::JsValue| format!("the download failed: {e:?}");
    let parts = js_sys::Array::of1(&js_sys::Uint8Array::from(bytes));
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob =
        web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options).map_err(fail)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(fail)?;
    let anchor = document()
        .ok_or("the page has no document")?
        .create_element("a")
        .map_err(fail)?
        .dyn_into::<web_sys::HtmlAnchorElement>()
        .map_err(|_| "not an anchor".to_string())?;
    anchor.set_href(&url);
    anchor.set_download(name);
    anchor.click();
    let _ = web_sys::Url::revoke_object_url(&url);
    Ok(format!("Downloaded {name}."))
}

/// Puts the lab's link in the address bar, without reloading or adding to the history.
fn show_link(query: &str) {
    if let Some(history) = web_sys::window().and_then(|w| w.history().ok()) {
        let _ = history.replace_state_with_url(
            &wasm_bindgen::JsValue::NULL,
            "",
            Some(&format!("?{query}")),
        );
    }
}

/// eframe's options for the page. eframe listens for `touchmove` on the document, where
/// Chromium makes listeners passive: a `preventDefault` there does nothing but log "Unable to
/// preventDefault inside passive event listener" on every move of a pinch. So it is not
/// called for a pointer move. The `touchstart` on the canvas still prevents it, and that is
/// what stops the browser scrolling or zooming the page under a touch.
fn web_options() -> eframe::WebOptions {
    eframe::WebOptions {
        should_prevent_default: Box::new(|event| {
            !matches!(event, eframe::egui::Event::PointerMoved(_))
        }),
        ..eframe::WebOptions::default()
    }
}

/// Gives `canvas` its WebGL context without multisampling, before eframe asks for one (a
/// canvas keeps the attributes of its first context). egui smooths its own edges, so the
/// browser's default 4x multisampling only multiplies the pixels to fill: on a software
/// renderer or a weak GPU it halved the frame rate. WebGL 2 first, as eframe does; where it is
/// missing, WebGL 1, eframe's fallback; where both are, nothing is made and eframe says so.
fn without_multisampling(canvas: &web_sys::HtmlCanvasElement) {
    let attributes = js_sys::Object::new();
    let set = js_sys::Reflect::set(
        &attributes,
        &wasm_bindgen::JsValue::from_str("antialias"),
        &wasm_bindgen::JsValue::FALSE,
    );
    if set.is_err() {
        return;
    }
    for kind in ["webgl2", "webgl"] {
        match canvas.get_context_with_context_options(kind, &attributes) {
            Ok(Some(_)) => return,
            Ok(None) => {}
            Err(why) => log::warn!("{kind} without multisampling: {why:?}"),
        }
    }
}

/// What the page gives the lab: its link, its file and download hooks, its shelf for
/// finished trials (opened already, or why not) and its pool of workers.
fn startup(shelf: Result<crate::shelf::PageShelf, String>) -> app::Startup {
    let query = web_sys::window()
        .and_then(|w| w.location().search().ok())
        .unwrap_or_default();
    let mut startup = app::host::link::from_query(&query);
    startup.save = Some(Box::new(download));
    startup.on_link = Some(Box::new(show_link));
    startup.on_hide = Some(Box::new(crate::hide::on_hide));
    let inbox = app::live::track::Inbox::default();
    let (picked, bundled, dropped) = (inbox.clone(), inbox.clone(), inbox.clone());
    startup.read_dropped = Some(Box::new(move |file| {
        crate::files::read_dropped(&dropped, file)
    }));
    startup.pick_files = Some(Box::new(move || crate::files::pick(&picked)));
    startup.bundled_track = Some(Box::new(move || crate::files::fetch_bundled(&bundled)));
    startup.files = Some(inbox);
    startup.page = web_sys::window().and_then(|w| {
        let l = w.location();
        Some(format!("{}{}", l.origin().ok()?, l.pathname().ok()?))
    });
    // Finished trials are kept in the browser's storage, so a reload can resume.
    match shelf {
        Ok(shelf) => startup.shelf = Some(Box::new(shelf)),
        Err(why) => log::warn!("finished trials are not kept: {why}"),
    }
    // One worker per hardware thread but the page's own, unless the link says otherwise;
    // none if workers cannot start (trials then run here).
    let size = startup.workers.unwrap_or_else(|| {
        web_sys::window()
            .map_or(1, |w| {
                (w.navigator().hardware_concurrency() as usize).saturating_sub(1)
            })
            .max(1)
    });
    if size > 0 {
        match crate::pool::WorkerPool::new(size) {
            Ok(pool) => startup.pool = Some(Box::new(pool)),
            Err(why) => {
                log::warn!("{why}");
                startup.warn(why);
            }
        }
    }
    startup
}

/// Starts the app on the page's canvas.
pub fn start() {
    // Log panics to the console and show them on the page.
    std::panic::set_hook(Box::new(|info| {
        console_error_panic_hook::hook(info);
        show_error(&format!(
            "The app crashed: {info}. Reload the page to start again."
        ));
    }));
    eframe::WebLogger::init(log::LevelFilter::Info).ok();
    expose_memory();

    wasm_bindgen_futures::spawn_local(async {
        let Some(canvas) = document()
            .and_then(|d| d.get_element_by_id(CANVAS_ID))
            .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
        else {
            show_error("The page has no canvas to draw on.");
            return;
        };
        without_multisampling(&canvas);
        // The kept trials are read before the lab starts, which asks for them at once.
        let shelf = crate::shelf::PageShelf::open().await;
        let result = eframe::WebRunner::new()
            .start(
                canvas,
                web_options(),
                Box::new(move |cc| {
                    Ok(Box::new(app::LabApp::new(
                        cc,
                        Some(Box::new(set_status)),
                        startup(shelf),
                    )))
                }),
            )
            .await;
        match result {
            Ok(()) => {
                if let Some(loading) = document().and_then(|d| d.get_element_by_id("loading")) {
                    loading.remove();
                }
            }
            Err(err) => {
                log::error!("start-up failed: {err:?}");
                show_error(&format!(
                    "The app could not start: {err:?}. It needs a browser with WebGL 2."
                ));
            }
        }
    });
}
