//! Files for the lab's tracked-run window: the browser's file picker and the bundled peg
//! trial. Both read in the background and put what they read, or why not, in the lab's
//! [`Inbox`], which the lab takes each frame.

use app::live::track::{Inbox, Incoming};
use wasm_bindgen::JsCast as _;
use wasm_bindgen::closure::Closure;
use wasm_bindgen_futures::JsFuture;

/// The bundled peg trial's files, copied into the page's `data/` by the build (`Trunk.toml`)
/// from `data/robot/`.
const BUNDLED: [&str; 2] = ["peg_trial_markers.csv", "peg_trial_post_force.csv"];

fn said(value: wasm_bindgen::JsValue) -> String {
    value
        .as_string()
        .or_else(|| {
            value
                .dyn_ref::<js_sys::Error>()
                .map(|e| String::from(e.message()))
        })
        .unwrap_or_else(|| format!("{value:?}"))
}

/// Opens the browser's file picker for CSV files; each file chosen goes to `inbox`.
pub fn pick(inbox: &Inbox) {
    let Some(document) = web_sys::window().and_then(|w| w.document()) else {
        return;
    };
    let Some(input) = document
        .create_element("input")
        .ok()
        .and_then(|e| e.dyn_into::<web_sys::HtmlInputElement>().ok())
    else {
        return;
    };
    input.set_type("file");
    input.set_multiple(true);
    input.set_accept(".csv,.txt,text/csv,text/plain");
    let inbox = inbox.clone();
    let chosen = input.clone();
    let on_change = Closure::<dyn FnMut()>::new(move || {
        let Some(files) = chosen.files() else {
            return;
        };
        for i in 0..files.length() {
            let Some(file) = files.item(i) else {
                continue;
            };
            let inbox = inbox.clone();
            wasm_bindgen_futures::spawn_local(async move {
                let text = JsFuture::from(file.text())
                    .await
                    .map(|t| t.as_string().unwrap_or_default())
                    .map_err(said);
                inbox.borrow_mut().push(Incoming {
                    name: file.name(),
                    text,
                });
            });
        }
    });
    input.set_onchange(Some(on_change.as_ref().unchecked_ref()));
    // The picker may be opened many times; each closure lives as long as the page.
    on_change.forget();
    input.click();
}

/// Fetches the bundled peg trial's files into `inbox`.
pub fn fetch_bundled(inbox: &Inbox) {
    for name in BUNDLED {
        let inbox = inbox.clone();
        wasm_bindgen_futures::spawn_local(async move {
            let text = fetch_text(&format!("data/{name}")).await;
            inbox.borrow_mut().push(Incoming {
                name: name.to_string(),
                text,
            });
        });
    }
}

async fn fetch_text(url: &str) -> Result<String, String> {
    let window = web_sys::window().ok_or("no window")?;
    let response: web_sys::Response = JsFuture::from(window.fetch_with_str(url))
        .await
        .map_err(said)?
        .dyn_into()
        .map_err(said)?;
    if !response.ok() {
        return Err(format!(
            "this page was built without the peg trial (HTTP {} for {url}): drop its files \
             instead",
            response.status()
        ));
    }
    let text = JsFuture::from(response.text().map_err(said)?)
        .await
        .map_err(said)?;
    Ok(text.as_string().unwrap_or_default())
}

/// Reads a file dropped on the page into `inbox`.
pub fn read_dropped(inbox: &Inbox, file: eframe::egui::DroppedFileHandle) {
    let inbox = inbox.clone();
    wasm_bindgen_futures::spawn_local(async move {
        let name = file.path().display().to_string();
        let text = file.bytes_async().await.and_then(|bytes| {
            String::from_utf8(bytes).map_err(|_| "it is not UTF-8 text".to_string())
        });
        inbox.borrow_mut().push(Incoming { name, text });
    });
}
