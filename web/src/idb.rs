//! The browser's IndexedDB, as little of it as the page's shelf needs: one database with one
//! object store of text under text keys, read whole when the page opens, written and deleted
//! one key at a time. Every call's failure is a message, never a panic.

use js_sys::{Array, Function, Promise};
use wasm_bindgen::closure::Closure;
use wasm_bindgen::{JsCast as _, JsValue};
use wasm_bindgen_futures::JsFuture;
use web_sys::{IdbDatabase, IdbObjectStore, IdbRequest, IdbTransaction, IdbTransactionMode};

/// The database's name, and its one object store's.
const DATABASE: &str = "snake-scatter";
const STORE: &str = "kept";

/// What a JavaScript error says.
pub fn said(e: &JsValue) -> String {
    e.dyn_ref::<js_sys::Error>()
        .map(|e| String::from(e.message()))
        .or_else(|| {
            e.dyn_ref::<web_sys::DomException>()
                .map(|e| format!("{}: {}", e.name(), e.message()))
        })
        .or_else(|| e.as_string())
        .unwrap_or_else(|| format!("{e:?}"))
}

/// The page's open database.
pub struct Database(IdbDatabase);

/// A promise of `request`'s success, made at once (so that its handlers are on the request
/// before any event can fire).
fn promise_of(request: &IdbRequest) -> Promise {
    Promise::new(&mut |resolve: Function, reject: Function| {
        request.set_onsuccess(Some(&resolve));
        request.set_onerror(Some(&reject));
    })
}

/// `request`'s result, once `promise` (its [`promise_of`]) has settled, or its error.
async fn finished(request: &IdbRequest, promise: Promise) -> Result<JsValue, String> {
    JsFuture::from(promise)
        .await
        .map_err(|_| match request.error() {
            Ok(Some(e)) => format!("{}: {}", e.name(), e.message()),
            _ => "the request failed".into(),
        })?;
    request.result().map_err(|e| said(&e))
}

/// How long opening the database may take before the page goes on without it, ms (a
/// version change another tab blocks, or a browser that never answers).
const OPEN_TIMEOUT_MS: i32 = 5_000;

/// A promise that resolves to `undefined` after `ms`.
fn after(ms: i32) -> Promise {
    Promise::new(&mut |resolve: Function, _| {
        let set = web_sys::window()
            .map(|w| w.set_timeout_with_callback_and_timeout_and_arguments_0(&resolve, ms));
        if !matches!(set, Some(Ok(_))) {
            let _ = resolve.call0(&JsValue::NULL);
        }
    })
}

/// Waits until `transaction` has committed, or says why it did not.
async fn committed(transaction: &IdbTransaction) -> Result<(), String> {
    let promise = Promise::new(&mut |resolve: Function, reject: Function| {
        transaction.set_oncomplete(Some(&resolve));
        transaction.set_onerror(Some(&reject));
        transaction.set_onabort(Some(&reject));
    });
    JsFuture::from(promise).await.map(|_| ()).map_err(|_| {
        transaction.error().map_or_else(
            || "the write was cut short".into(),
            |e| format!("{}: {}", e.name(), e.message()),
        )
    })
}

/// Opens version `version` of the database (the one it has, if `None`), making the store if
/// it upgrades (a new database upgrades from nothing).
async fn open_version(
    factory: &web_sys::IdbFactory,
    version: Option<u32>,
) -> Result<IdbDatabase, String> {
    let request = match version {
        Some(version) => factory.open_with_u32(DATABASE, version),
        None => factory.open(DATABASE),
    }
    .map_err(|e| said(&e))?;
    let upgrade = Closure::<dyn FnMut(web_sys::Event)>::new(|event: web_sys::Event| {
        let db = event
            .target()
            .and_then(|t| t.dyn_into::<IdbRequest>().ok())
            .and_then(|r| r.result().ok())
            .and_then(|r| r.dyn_into::<IdbDatabase>().ok());
        if let Some(db) = db
            && !db.object_store_names().contains(STORE)
            && let Err(e) = db.create_object_store(STORE)
        {
            log::warn!("could not make the store of kept trials: {}", said(&e));
        }
    });
    request.set_onupgradeneeded(Some(upgrade.as_ref().unchecked_ref()));
    let opened = promise_of(&request);
    let first = Promise::race(&Array::of2(&opened, &after(OPEN_TIMEOUT_MS)));
    let db = match JsFuture::from(first).await {
        Ok(v) if v.is_undefined() => Err(format!(
            "IndexedDB did not open in {} s",
            OPEN_TIMEOUT_MS / 1000
        )),
        _ => finished(&request, opened).await,
    };
    request.set_onupgradeneeded(None);
    db?.dyn_into()
        .map_err(|_| "IndexedDB gave no database".into())
}

impl Database {
    /// Opens the page's database, making its store the first time (or if something else
    /// made the database without it).
    pub async fn open() -> Result<Self, String> {
        let factory = web_sys::window()
            .ok_or("the page has no window")?
            .indexed_db()
            .map_err(|e| said(&e))?
            .ok_or("the browser has no IndexedDB")?;
        let mut db = open_version(&factory, None).await?;
        if !db.object_store_names().contains(STORE) {
            let next = db.version() as u32 + 1;
            db.close();
            db = open_version(&factory, Some(next)).await?;
        }
        // Another tab of a later version asks for the database: this one lets it go.
        let close = Closure::<dyn FnMut(web_sys::Event)>::new({
            let db = db.clone();
            move |_| db.close()
        });
        db.set_onversionchange(Some(close.as_ref().unchecked_ref()));
        close.forget();
        Ok(Self(db))
    }

    /// A transaction on the store, and the store in it.
    fn store(&self, mode: IdbTransactionMode) -> Result<(IdbTransaction, IdbObjectStore), String> {
        let transaction = self
            .0
            .transaction_with_str_and_mode(STORE, mode)
            .map_err(|e| said(&e))?;
        let store = transaction.object_store(STORE).map_err(|e| said(&e))?;
        Ok((transaction, store))
    }

    /// Every key and its text.
    pub async fn read_all(&self) -> Result<Vec<(String, String)>, String> {
        let (_, store) = self.store(IdbTransactionMode::Readonly)?;
        let keys = store.get_all_keys().map_err(|e| said(&e))?;
        let values = store.get_all().map_err(|e| said(&e))?;
        // Both promises first, so that neither request can succeed unheard.
        let (keys_done, values_done) = (promise_of(&keys), promise_of(&values));
        let keys: Array = finished(&keys, keys_done).await?.unchecked_into();
        let values: Array = finished(&values, values_done).await?.unchecked_into();
        Ok(keys
            .iter()
            .zip(values.iter())
            .filter_map(|(k, v)| Some((k.as_string()?, v.as_string()?)))
            .collect())
    }

    /// Puts `value` under `key` and waits until it is written. A refusal for want of room
    /// says so first: `QuotaExceededError: ...`.
    pub async fn put(&self, key: &str, value: &str) -> Result<(), String> {
        let (transaction, store) = self.store(IdbTransactionMode::Readwrite)?;
        store
            .put_with_key(&JsValue::from_str(value), &JsValue::from_str(key))
            .map_err(|e| said(&e))?;
        commit(&transaction);
        committed(&transaction).await
    }

    /// Deletes `key` and waits until it is gone.
    pub async fn delete(&self, key: &str) -> Result<(), String> {
        let (transaction, store) = self.store(IdbTransactionMode::Readwrite)?;
        store
            .delete(&JsValue::from_str(key))
            .map_err(|e| said(&e))?;
        commit(&transaction);
        committed(&transaction).await
    }
}

/// Asks the browser to commit `transaction` now rather than once the page's task ends, where
/// it can (`IDBTransaction.commit`). A write made as the page closes may still not land: the
/// copy staged in `localStorage` (see the shelf) is what keeps it.
fn commit(transaction: &IdbTransaction) {
    let commit = js_sys::Reflect::get(transaction, &JsValue::from_str("commit"));
    if let Ok(commit) = commit.and_then(|f| f.dyn_into::<Function>())
        && let Err(e) = commit.call0(transaction)
    {
        log::warn!("could not commit a write of kept trials: {}", said(&e));
    }
}
