//! Keeps finished trials when the page goes away: the lab's flush runs on `pagehide` (the tab
//! closes or is navigated away from; the run's lease is let go too, so that a reload finds
//! the run free) and on `visibilitychange` to hidden (it is sent to the background, where a
//! browser may discard it without another frame).

use std::cell::RefCell;
use std::rc::Rc;
use wasm_bindgen::JsCast;
use wasm_bindgen::closure::Closure;

/// Calls `flush` whenever the page is hidden (with `false`) or closed (with `true`).
pub fn on_hide(flush: Box<dyn FnMut(bool)>) {
    let (Some(window), Some(document)) = (
        web_sys::window(),
        web_sys::window().and_then(|w| w.document()),
    ) else {
        log::warn!("no window: finished trials are written in batches only");
        return;
    };
    let flush = Rc::new(RefCell::new(flush));
    let on_pagehide = {
        let flush = Rc::clone(&flush);
        Closure::<dyn FnMut()>::new(move || (flush.borrow_mut())(true))
    };
    let on_visibility = {
        let document = document.clone();
        Closure::<dyn FnMut()>::new(move || {
            if document.visibility_state() == web_sys::VisibilityState::Hidden {
                (flush.borrow_mut())(false);
            }
        })
    };
    let listened = window
        .add_event_listener_with_callback("pagehide", on_pagehide.as_ref().unchecked_ref())
        .and_then(|()| {
            document.add_event_listener_with_callback(
                "visibilitychange",
                on_visibility.as_ref().unchecked_ref(),
            )
        });
    if let Err(err) = listened {
        log::warn!("finished trials are written in batches only: {err:?}");
    }
    // The listeners live as long as the page.
    on_pagehide.forget();
    on_visibility.forget();
}
