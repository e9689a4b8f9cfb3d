//! The page's [`Shelf`]: the browser's `localStorage`, where the lab keeps finished trials
//! between visits (see `app::keep`). It is synchronous and small (some 5 MB a site), which the
//! lab's compact records and its 4 MB bound fit; a write it refuses (its quota, private
//! browsing) is an error the lab reports, never a panic.

use app::keep::Shelf;
use wasm_bindgen::JsCast as _;

/// The browser's `localStorage`.
pub struct LocalShelf(web_sys::Storage);

impl LocalShelf {
    /// The page's `localStorage`, or why there is none.
    pub fn open() -> Result<Self, String> {
        let window = web_sys::window().ok_or("the page has no window")?;
        match window.local_storage() {
            Ok(Some(storage)) => Ok(Self(storage)),
            Ok(None) => Err("the browser has no local storage".into()),
            Err(e) => Err(format!("local storage is off: {}", said(&e))),
        }
    }
}

/// What a JavaScript error says.
fn said(e: &wasm_bindgen::JsValue) -> String {
    e.dyn_ref::<js_sys::Error>()
        .map(|e| String::from(e.message()))
        .or_else(|| e.as_string())
        .unwrap_or_else(|| format!("{e:?}"))
}

impl Shelf for LocalShelf {
    fn get(&self, key: &str) -> Option<String> {
        self.0.get_item(key).ok().flatten()
    }

    fn set(&mut self, key: &str, value: &str) -> Result<(), String> {
        self.0.set_item(key, value).map_err(|e| said(&e))
    }

    fn remove(&mut self, key: &str) {
        let _ = self.0.remove_item(key);
    }

    fn keys(&self) -> Vec<String> {
        let n = self.0.length().unwrap_or(0);
        (0..n)
            .filter_map(|i| self.0.key(i).ok().flatten())
            .collect()
    }
}
