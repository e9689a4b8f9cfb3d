//! Where a host keeps text between visits: a key-value store ([`Shelf`]). The page's is the
//! browser's IndexedDB and `localStorage` (in the `web` crate); [`MemoryShelf`] keeps it in
//! memory, for tests and hosts without storage.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::rc::Rc;

/// A host's store of text under text keys, shared with others (the lab only touches keys
/// under its own prefix).
pub trait Shelf {
    /// The text under `key`, if any.
    fn get(&self, key: &str) -> Option<String>;
    /// Puts `value` under `key`, replacing what was there, or says why it cannot (the
    /// browser's quota is full, storage is off).
    fn set(&mut self, key: &str, value: &str) -> Result<(), String>;
    /// Removes `key` and its text, if there.
    fn remove(&mut self, key: &str);
    /// Every key it holds.
    fn keys(&self) -> Vec<String>;
    /// The most characters of kept trials it should hold, if it knows (the page's says from
    /// the browser's quota); the keeper's [`BOUND`](super::BOUND) if `None`.
    fn bound(&self) -> Option<usize> {
        None
    }
}

/// A shelf in memory. Clones share the same contents, so a test can hand one to a lab and
/// look at it, or hand it to the next lab as a reloaded page would find it.
#[derive(Clone, Debug, Default)]
pub struct MemoryShelf {
    items: Rc<RefCell<BTreeMap<String, String>>>,
    /// The most characters (keys and values) it holds, like a browser's quota; none if
    /// `None`.
    quota: Option<usize>,
}

impl MemoryShelf {
    /// An empty shelf that refuses to hold more than `quota` characters of keys and values.
    pub fn with_quota(quota: usize) -> Self {
        Self {
            quota: Some(quota),
            ..Self::default()
        }
    }

    /// The characters of keys and values it holds.
    pub fn chars(&self) -> usize {
        self.items
            .borrow()
            .iter()
            .map(|(k, v)| k.len() + v.len())
            .sum()
    }
}

impl Shelf for MemoryShelf {
    fn get(&self, key: &str) -> Option<String> {
        self.items.borrow().get(key).cloned()
    }

    fn set(&mut self, key: &str, value: &str) -> Result<(), String> {
        if let Some(quota) = self.quota {
            let old = self
                .items
                .borrow()
                .get(key)
                .map_or(0, |v| key.len() + v.len());
            if self.chars() - old + key.len() + value.len() > quota {
                return Err("the quota is exceeded".into());
            }
        }
        self.items.borrow_mut().insert(key.into(), value.into());
        Ok(())
    }

    fn remove(&mut self, key: &str) {
        self.items.borrow_mut().remove(key);
    }

    fn keys(&self) -> Vec<String> {
        self.items.borrow().keys().cloned().collect()
    }
}
