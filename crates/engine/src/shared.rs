//! What the runs of one caller share: a trade's points run the same analysis on scenarios that
//! differ in a few keys, and a study keeps in a [`SharedStore`] what is expensive and depends
//! only on the part of its scenario those keys leave alone (a nominal design), under a key that
//! spells that part out. Each key is computed once, also when points ask for it concurrently
//! (the others wait for the first); a failed computation is not kept (the next asker retries
//! and reports its own error).

use std::any::Any;
use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, PoisonError};

/// One key's value, once computed.
type Slot = Arc<Mutex<Option<Arc<dyn Any + Send + Sync>>>>;

/// A store of computed values by key, shared by concurrent runs (module docs).
#[derive(Default)]
pub struct SharedStore {
    slots: Mutex<HashMap<String, Slot>>,
    computed: AtomicUsize,
    reused: AtomicUsize,
}

impl std::fmt::Debug for SharedStore {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (computed, reused) = self.counts();
        f.debug_struct("SharedStore")
            .field("computed", &computed)
            .field("reused", &reused)
            .finish()
    }
}

impl SharedStore {
    /// An empty store.
    pub fn new() -> Self {
        Self::default()
    }

    /// The value under `key`, computing it with `f` if no run has yet. A value of another type
    /// under the same key is recomputed (keys should name the study that owns them).
    ///
    /// # Errors
    /// `f`'s error (nothing is stored then).
    pub fn get_or_try_insert<T, E>(
        &self,
        key: &str,
        f: impl FnOnce() -> Result<T, E>,
    ) -> Result<Arc<T>, E>
    where
        T: Any + Send + Sync,
    {
        let slot = {
            let mut slots = self.slots.lock().unwrap_or_else(PoisonError::into_inner);
            Arc::clone(slots.entry(key.to_string()).or_default())
        };
        let mut value = slot.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(v) = value.as_ref()
            && let Ok(t) = Arc::clone(v).downcast::<T>()
        {
            self.reused.fetch_add(1, Ordering::Relaxed);
            return Ok(t);
        }
        let t = Arc::new(f()?);
        *value = Some(Arc::clone(&t) as Arc<dyn Any + Send + Sync>);
        self.computed.fetch_add(1, Ordering::Relaxed);
        Ok(t)
    }

    /// (values computed, values reused) so far.
    pub fn counts(&self) -> (usize, usize) {
        (
            self.computed.load(Ordering::Relaxed),
            self.reused.load(Ordering::Relaxed),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Truth: the contract. One computation per key under concurrency, the same value to every
    /// asker, other keys independent, a failure not stored.
    #[test]
    fn each_key_is_computed_once_even_concurrently_and_failures_are_retried() {
        let store = SharedStore::new();
        let calls = AtomicUsize::new(0);
        std::thread::scope(|s| {
            for _ in 0..8 {
                s.spawn(|| {
                    let v = store
                        .get_or_try_insert("a", || {
                            calls.fetch_add(1, Ordering::SeqCst);
                            std::thread::sleep(std::time::Duration::from_millis(20));
                            Ok::<_, ()>(42_u64)
                        })
                        .expect("computes");
                    assert_eq!(*v, 42);
                });
            }
        });
        assert_eq!(calls.load(Ordering::SeqCst), 1);
        assert_eq!(store.counts(), (1, 7));
        let b = store.get_or_try_insert("b", || Ok::<_, ()>(String::from("x")));
        assert_eq!(b.expect("b").as_str(), "x");
        let fail = store.get_or_try_insert::<u8, &str>("c", || Err("no"));
        assert_eq!(fail.expect_err("fails"), "no");
        let retry = store.get_or_try_insert::<u8, &str>("c", || Ok(7));
        assert_eq!(*retry.expect("retried"), 7);
        assert_eq!(store.counts(), (3, 7));
    }
}
