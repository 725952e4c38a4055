//! No wrong number with exit 0: over 2000 random valid configs (four
//! batches, from a seeded generator), a run that succeeds has only finite
//! numbers in its summary and samples (nulls only where an AF's static
//! extreme is negligible), an error estimate within its bound, and held
//! less heap than the cap; a run that fails does so with a typed error of
//! exit 2 or 3. Heap is measured by a counting allocator, per thread.

mod common;

use bridgedyn::commands::run::compute;
use bridgedyn::engine::crossing::MAX_RUN_MEMORY;
use common::random::{Random, random_scenario};
use serde_json::Value;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static LIVE: Cell<usize> = const { Cell::new(0) };
    static PEAK: Cell<usize> = const { Cell::new(0) };
}

fn grow(bytes: usize) {
    let _ = LIVE.try_with(|live| {
        let now = live.get() + bytes;
        live.set(now);
        let _ = PEAK.try_with(|peak| peak.set(peak.get().max(now)));
    });
}

fn shrink(bytes: usize) {
    let _ = LIVE.try_with(|live| live.set(live.get().saturating_sub(bytes)));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        grow(layout.size());
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        shrink(layout.size());
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        shrink(layout.size());
        grow(new_size);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Every number of a JSON document, with its path; nulls are `None`.
fn numbers(value: &Value, path: &str, out: &mut Vec<(String, Option<f64>)>) {
    match value {
        Value::Number(n) => out.push((path.into(), n.as_f64())),
        Value::Null => out.push((path.into(), None)),
        Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                numbers(v, &format!("{path}[{i}]"), out);
            }
        }
        Value::Object(map) => {
            for (k, v) in map {
                numbers(v, &format!("{path}.{k}"), out);
            }
        }
        _ => {}
    }
}

/// Runs configs `first..first + count` of the sample and checks each.
fn batch(first: u64, count: u64) {
    let (mut ok, mut failed, mut largest_heap) = (0, 0, 0usize);
    for case in first..first + count {
        let mut r = Random(0x5eed_0000 + case);
        let scenario = random_scenario(&mut r);
        let before = LIVE.with(Cell::get);
        PEAK.with(|p| p.set(before));
        let outcome = compute(&scenario, true);
        let heap = PEAK.with(Cell::get) - before;
        largest_heap = largest_heap.max(heap);
        assert!(heap <= MAX_RUN_MEMORY, "case {case}: {heap} bytes of heap");
        let outcome = match outcome {
            Ok(outcome) => outcome,
            Err(e) => {
                assert!(matches!(e.exit_code(), 2 | 3), "case {case}: {e}");
                assert!(!e.to_string().is_empty());
                failed += 1;
                continue;
            }
        };
        let summary = serde_json::to_value(&outcome.summary).unwrap();
        let mut all = Vec::new();
        numbers(&summary, "", &mut all);
        for (path, value) in &all {
            match value {
                Some(v) => assert!(v.is_finite(), "case {case}: {path} = {v}"),
                None => assert!(
                    path.contains(".afd_max")
                        || path.contains(".afm_max")
                        || path.contains(".x_at_af")
                        || path.ends_with("x_at_contact_lost")
                        // Strings, not numbers: `[load]` names no preset,
                        // a config may have no title.
                        || path.ends_with(".vehicle.preset")
                        || path == ".title"
                        // The adaptive pair has no fixed step; a fixed
                        // step no tolerance.
                        || path == ".step"
                        || path == ".step_s"
                        || path == ".tolerance",
                    "case {case}: {path} is null"
                ),
            }
        }
        let s = &outcome.summary;
        assert!(
            s.error_estimate <= s.error_bound,
            "case {case}: {} > {}",
            s.error_estimate,
            s.error_bound
        );
        for sample in &outcome.samples {
            let values = [sample.t, sample.x, sample.interaction_force];
            let states = sample.dofs.iter().chain(&sample.dof_accelerations);
            assert!(
                values
                    .iter()
                    .chain(states)
                    .chain(&sample.phi)
                    .all(|v| v.is_finite()),
                "case {case}"
            );
        }
        ok += 1;
    }
    println!(
        "configs {first}..{}: {ok} ran with exit 0, {failed} failed with a typed error; \
         largest heap of a run {} kB",
        first + count,
        largest_heap / 1024
    );
    assert!(ok > count / 4, "too few successful runs to test: {ok}");
}

#[test]
fn valid_configs_0_to_500() {
    batch(0, 500);
}

#[test]
fn valid_configs_500_to_1000() {
    batch(500, 500);
}

#[test]
fn valid_configs_1000_to_1500() {
    batch(1000, 500);
}

#[test]
fn valid_configs_1500_to_2000() {
    batch(1500, 500);
}
