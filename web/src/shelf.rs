//! The page's [`Shelf`] (see `app::keep`): the batches of kept trials in IndexedDB, whose
//! bound is the browser's quota for the site, and everything else (the index of kept runs,
//! the runs' leases) in `localStorage`, which tabs read and write at once.
//!
//! **A copy in memory.** The shelf is synchronous and IndexedDB is not, so the page reads the
//! whole store before the lab starts and keeps a copy of it, which every read answers from.
//! A write changes the copy at once and lands in IndexedDB a moment later.
//!
//! **Staged in `localStorage`.** Each batch is written to `localStorage` too, at once, and
//! taken out again when IndexedDB has it: a tab closed before its write landed leaves the
//! batch there, and the next page to open moves it across. That is also how the batches an
//! earlier version of the lab kept in `localStorage` come across, once.
//!
//! **Tabs.** What a tab writes or deletes it also tells the page's other tabs on a
//! `BroadcastChannel`, so that each tab's copy stays the store's (a tab watching another's
//! run sees its batches as they are written). A page opening hears the channel before it
//! reads the store, and applies what it heard after.
//!
//! **Room.** The bound the lab keeps to is half the room the browser says the site has
//! (`navigator.storage.estimate()`) plus what is kept already, no less than the 4 MB of
//! `localStorage` and no more than [`MOST`]; the page asks the browser to keep its storage
//! (`navigator.storage.persist()`) when it first writes a batch. A write IndexedDB refuses
//! for want of room (`QuotaExceededError`) is lost, and said on the next write, which the lab
//! then makes room for; a write it refuses for another reason stays staged, for the next page
//! to move across. IndexedDB that is missing, or does not open in 5 s, leaves the batches in
//! `localStorage`, within the lab's 4 MB bound, as before.
//!
//! **Left as it is.** A tab of an earlier version of the lab, open at the same time, keeps to
//! 4 MB of the shared index, and may evict what a tab of this version kept beyond it.

use crate::idb::{Database, said};
use app::keep::{BOUND, Shelf, is_batch_key};
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::rc::Rc;
use wasm_bindgen::JsCast as _;
use wasm_bindgen::closure::Closure;
use wasm_bindgen_futures::{JsFuture, spawn_local};

/// The most characters of kept trials the page keeps, whatever the quota: the copy in memory
/// holds them all (some 150,000 default trials).
pub const MOST: usize = 200_000_000;
/// The channel tabs tell each other their writes on.
const CHANNEL: &str = "snake-scatter/kept/v1";

/// The browser's `localStorage`.
struct Local(web_sys::Storage);

impl Local {
    fn open() -> Result<Self, String> {
        let window = web_sys::window().ok_or("the page has no window")?;
        match window.local_storage() {
            Ok(Some(storage)) => Ok(Self(storage)),
            Ok(None) => Err("the browser has no local storage".into()),
            Err(e) => Err(format!("local storage is off: {}", said(&e))),
        }
    }

    fn get(&self, key: &str) -> Option<String> {
        self.0.get_item(key).ok().flatten()
    }

    fn set(&self, key: &str, value: &str) -> Result<(), String> {
        self.0.set_item(key, value).map_err(|e| said(&e))
    }

    fn remove(&self, key: &str) {
        let _ = self.0.remove_item(key);
    }

    fn keys(&self) -> Vec<String> {
        let n = self.0.length().unwrap_or(0);
        (0..n)
            .filter_map(|i| self.0.key(i).ok().flatten())
            .collect()
    }
}

/// The batches as this tab knows them, what went wrong with a write since last asked, and
/// how many times each key was written here (so that a write that lands takes its staged
/// copy out only if no later write staged another).
#[derive(Default)]
struct Copy {
    batches: BTreeMap<String, String>,
    failed: Option<String>,
    writes: BTreeMap<String, u64>,
    /// A write IndexedDB refused for another reason than room was logged.
    warned: bool,
}

/// IndexedDB, this tab's copy of it, and the channel to the other tabs.
struct Kept {
    db: Rc<Database>,
    copy: Rc<RefCell<Copy>>,
    channel: Option<web_sys::BroadcastChannel>,
    bound: usize,
    asked_to_persist: bool,
}

/// The page's shelf.
pub struct PageShelf {
    local: Rc<Local>,
    /// None without IndexedDB: the batches stay in `localStorage`.
    kept: Option<Kept>,
}

impl PageShelf {
    /// Opens the page's storage and reads its kept trials, or says why nothing can be kept.
    pub async fn open() -> Result<Self, String> {
        let local = Rc::new(Local::open()?);
        let kept = match Kept::open(&local).await {
            Ok(kept) => Some(kept),
            Err(why) => {
                log::warn!("finished trials are kept in local storage only (4 MB): {why}");
                None
            }
        };
        Ok(Self { local, kept })
    }
}

/// A message on the channel: `[key]` deletes, `[key, value]` writes.
fn message(key: &str, value: Option<&str>) -> js_sys::Array {
    let message = js_sys::Array::of1(&key.into());
    if let Some(value) = value {
        message.push(&value.into());
    }
    message
}

/// Applies a channel message to `copy`.
fn apply(copy: &mut Copy, data: &wasm_bindgen::JsValue) {
    let Some(data) = data.dyn_ref::<js_sys::Array>() else {
        return;
    };
    let (Some(key), value) = (data.get(0).as_string(), data.get(1).as_string()) else {
        return;
    };
    if !is_batch_key(&key) {
        return;
    }
    match value {
        Some(value) => copy.batches.insert(key, value),
        None => copy.batches.remove(&key),
    };
}

/// Listens on the channel: what other tabs write goes into `copy`, or into `heard` while that
/// is `Some` (the store is being read). None if there is no channel.
fn listen(
    copy: &Rc<RefCell<Copy>>,
    heard: &Rc<RefCell<Option<Vec<wasm_bindgen::JsValue>>>>,
) -> Option<web_sys::BroadcastChannel> {
    let channel = web_sys::BroadcastChannel::new(CHANNEL)
        .map_err(|e| {
            log::warn!(
                "tabs cannot tell each other their kept trials: {}",
                said(&e)
            )
        })
        .ok()?;
    let (copy, heard) = (Rc::clone(copy), Rc::clone(heard));
    let listen =
        Closure::<dyn FnMut(web_sys::MessageEvent)>::new(move |event: web_sys::MessageEvent| {
            match heard.borrow_mut().as_mut() {
                Some(heard) => heard.push(event.data()),
                None => apply(&mut copy.borrow_mut(), &event.data()),
            }
        });
    channel.set_onmessage(Some(listen.as_ref().unchecked_ref()));
    // It listens as long as the page (or until the channel closes).
    listen.forget();
    Some(channel)
}

impl Kept {
    async fn open(local: &Rc<Local>) -> Result<Self, String> {
        let db = Rc::new(Database::open().await?);
        let copy = Rc::new(RefCell::new(Copy::default()));
        // Heard while the store is read, applied after it.
        let heard = Rc::new(RefCell::new(Some(Vec::new())));
        let channel = listen(&copy, &heard);
        // What is staged, read after the channel listens and before IndexedDB: a batch
        // written before either is in one of them, or else the channel brings it.
        let staged: Vec<(String, String)> = local
            .keys()
            .into_iter()
            .filter(|k| is_batch_key(k))
            .filter_map(|k| Some((k.clone(), local.get(&k)?)))
            .collect();
        let read = match db.read_all().await {
            Ok(read) => read,
            Err(why) => {
                if let Some(channel) = &channel {
                    channel.set_onmessage(None);
                    channel.close();
                }
                return Err(why);
            }
        };
        {
            let mut copy = copy.borrow_mut();
            copy.batches = read.into_iter().filter(|(k, _)| is_batch_key(k)).collect();
            for data in heard.borrow_mut().take().unwrap_or_default() {
                apply(&mut copy, &data);
            }
        }
        let size: usize = copy
            .borrow()
            .batches
            .iter()
            .map(|(k, v)| k.len() + v.len())
            .sum();
        let mut kept = Self {
            db,
            copy,
            channel,
            bound: bound(size).await,
            asked_to_persist: false,
        };
        kept.move_staged(local, staged);
        Ok(kept)
    }

    /// Moves the batches that were staged in `localStorage` (by a tab that closed before they
    /// landed, or kept there by an earlier version of the lab) into IndexedDB. An empty one
    /// (an earlier version's mark of a batch it could not find) never replaces a batch.
    fn move_staged(&mut self, local: &Rc<Local>, staged: Vec<(String, String)>) {
        for (key, value) in staged {
            let held = self
                .copy
                .borrow()
                .batches
                .get(&key)
                .is_some_and(|v| !v.is_empty());
            if value.is_empty() && held {
                local.remove(&key);
            } else {
                self.write(local, &key, value);
            }
        }
    }

    /// Writes `value` under `key`: into the copy and to the other tabs at once, into
    /// IndexedDB soon, and out of `localStorage` (where it is staged) once it is there.
    fn write(&mut self, local: &Rc<Local>, key: &str, value: String) {
        if let Some(channel) = &self.channel {
            let _ = channel.post_message(&message(key, Some(&value)));
        }
        let write = {
            let mut copy = self.copy.borrow_mut();
            copy.batches.insert(key.into(), value.clone());
            let n = copy.writes.entry(key.into()).or_default();
            *n += 1;
            *n
        };
        let (db, copy, local, key) = (
            Rc::clone(&self.db),
            Rc::clone(&self.copy),
            Rc::clone(local),
            key.to_string(),
        );
        spawn_local(async move {
            let landed = db.put(&key, &value).await;
            let mut copy = copy.borrow_mut();
            let last = copy.writes.get(&key) == Some(&write);
            match landed {
                // Unless this tab wrote the key again since, or another tab staged it anew.
                Ok(()) if last && local.get(&key).as_deref() == Some(value.as_str()) => {
                    local.remove(&key);
                }
                Ok(()) => {}
                // No room: the lab makes some at its next write. The batch is lost (a read
                // finds it missing and its trials run again), so its staged copy goes too.
                Err(why) if why.starts_with("QuotaExceededError") => {
                    if last {
                        local.remove(&key);
                    }
                    copy.failed = Some(why);
                }
                // Anything else: the staged copy stays, for the next page to move across.
                Err(why) => {
                    if !std::mem::replace(&mut copy.warned, true) {
                        log::warn!("IndexedDB refused a batch of kept trials: {why}");
                    }
                }
            }
            if last {
                copy.writes.remove(&key);
            }
        });
    }

    /// Asks the browser, once, to keep the site's storage rather than clear it under
    /// pressure.
    fn persist(&mut self) {
        if std::mem::replace(&mut self.asked_to_persist, true) {
            return;
        }
        let Some(storage) = web_sys::window().map(|w| w.navigator().storage()) else {
            return;
        };
        spawn_local(async move {
            match storage.persist().map(JsFuture::from) {
                Ok(asked) => match asked.await {
                    Ok(granted) if granted.as_bool() == Some(true) => {
                        log::info!("the browser keeps this site's storage");
                    }
                    _ => log::info!(
                        "the browser may clear this site's storage when it runs short of space"
                    ),
                },
                Err(e) => log::info!("could not ask to keep storage: {}", said(&e)),
            }
        });
    }
}

/// Half the room the browser says the site has, plus what the lab keeps already (in
/// characters, each at most two bytes), within [`BOUND`] and [`MOST`].
async fn bound(kept: usize) -> usize {
    let estimate = async {
        let storage = web_sys::window()?.navigator().storage();
        let estimate = JsFuture::from(storage.estimate().ok()?).await.ok()?;
        let estimate: web_sys::StorageEstimate = estimate.unchecked_into();
        Some((estimate.get_quota()?, estimate.get_usage().unwrap_or(0.0)))
    };
    match estimate.await {
        Some((quota, usage)) => {
            let room = ((quota - usage).max(0.0) / 4.0) as usize;
            (kept + room).clamp(BOUND, MOST)
        }
        None => {
            log::warn!("the browser does not say how much it keeps: the lab keeps 4 MB");
            BOUND
        }
    }
}

impl Shelf for PageShelf {
    fn get(&self, key: &str) -> Option<String> {
        match &self.kept {
            Some(kept) if is_batch_key(key) => kept
                .copy
                .borrow()
                .batches
                .get(key)
                .cloned()
                .or_else(|| self.local.get(key)),
            _ => self.local.get(key),
        }
    }

    fn set(&mut self, key: &str, value: &str) -> Result<(), String> {
        let Some(kept) = self.kept.as_mut().filter(|_| is_batch_key(key)) else {
            return self.local.set(key, value);
        };
        if let Some(why) = kept.copy.borrow_mut().failed.take() {
            return Err(format!("the browser's storage refused a write: {why}"));
        }
        kept.persist();
        // Staged, if there is room; IndexedDB has it a moment later either way.
        let _ = self.local.set(key, value);
        kept.write(&self.local, key, value.into());
        Ok(())
    }

    fn remove(&mut self, key: &str) {
        self.local.remove(key);
        let Some(kept) = self.kept.as_mut().filter(|_| is_batch_key(key)) else {
            return;
        };
        kept.copy.borrow_mut().batches.remove(key);
        if let Some(channel) = &kept.channel {
            let _ = channel.post_message(&message(key, None));
        }
        let (db, key) = (Rc::clone(&kept.db), key.to_string());
        spawn_local(async move {
            if let Err(why) = db.delete(&key).await {
                log::warn!("could not delete kept trials {key}: {why}");
            }
        });
    }

    fn keys(&self) -> Vec<String> {
        let mut keys = self.local.keys();
        if let Some(kept) = &self.kept {
            let staged: std::collections::BTreeSet<String> = keys.iter().cloned().collect();
            keys.extend(
                kept.copy
                    .borrow()
                    .batches
                    .keys()
                    .filter(|k| !staged.contains(*k))
                    .cloned(),
            );
        }
        keys
    }

    fn bound(&self) -> Option<usize> {
        self.kept.as_ref().map(|k| k.bound)
    }
}
