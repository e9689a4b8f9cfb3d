//! The shelf keys of kept runs, and the hashes that name them.

use sim::Plan;

/// Every key of the lab's on the shelf starts with this.
pub const PREFIX: &str = "snake-scatter/kept/v1/";
/// The key of the index of kept runs.
pub(super) const INDEX: &str = "snake-scatter/kept/v1/index";

/// A 64-bit FNV-1a hash of `text`.
pub(super) fn fnv(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |hash, b| {
        (hash ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The key of `plan`'s kept trials: its text and the version of the integration its records
/// come from (`sim::experiment::trial::RECORDS_VERSION`), so that trials of the same plan kept
/// by an earlier version, with other bits, are dropped rather than mixed in.
pub fn plan_key(plan: &Plan) -> u64 {
    let text = serde_json::to_string(plan).unwrap_or_default();
    let version = sim::experiment::trial::RECORDS_VERSION;
    fnv(&format!("records/{version}:{text}"))
}

/// The key by which `config`'s kept trials are offered.
pub fn config_key(config: &sim::Config) -> u64 {
    fnv(&serde_json::to_string(config).unwrap_or_default())
}

/// The shelf key of batch `n` of the run of plan `plan`.
pub(super) fn batch_key(plan: u64, n: u32) -> String {
    format!("{PREFIX}{plan:016x}/{n}")
}

/// Whether `key` is the shelf key of a batch of kept trials (`<PREFIX><plan>/<n>`).
pub fn is_batch_key(key: &str) -> bool {
    key.strip_prefix(PREFIX)
        .and_then(|rest| rest.split_once('/'))
        .is_some_and(|(plan, n)| {
            plan.len() == 16
                && plan.bytes().all(|b| b.is_ascii_hexdigit())
                && !n.is_empty()
                && n.bytes().all(|b| b.is_ascii_digit())
        })
}
