//! Bitwise-identical results for 1, 2 and 4 threads.

use super::common::*;

#[test]
fn same_state_for_1_2_and_4_threads() {
    let base = compressed_box(12, 5.0, 0.5, 7);
    let mut reference = None;
    for threads in [1, 2, 4] {
        let mut w = base.clone();
        run_in_pool(&mut w, 1000, threads);
        assert!(
            w.active_contacts() > 500,
            "the box must be in contact: {} contacts",
            w.active_contacts()
        );
        let fp = fingerprint(&w);
        match &reference {
            None => reference = Some(fp),
            Some(r) => assert!(r == &fp, "state differs with {threads} threads"),
        }
    }
}
