//! A serialised world restores bitwise and continues on the same trajectory.

use super::common::*;
use gbdem_engine::World;

fn roundtrip(w: &World) -> World {
    let bytes = postcard::to_stdvec(w).unwrap();
    let back: World = postcard::from_bytes(&bytes).unwrap();
    assert_eq!(
        postcard::to_stdvec(&back).unwrap(),
        bytes,
        "round trip is not bitwise"
    );
    back
}

#[test]
fn continuing_from_a_checkpoint_equals_never_stopping() {
    let mut straight = compressed_box(10, 2.0, 0.5, 3);
    let mut stopped = straight.clone();
    run_in_pool(&mut straight, 500, 2);
    run_in_pool(&mut stopped, 250, 2);
    let mut resumed = roundtrip(&stopped);
    drop(stopped);
    run_in_pool(&mut resumed, 250, 1);
    assert_eq!(fingerprint(&straight), fingerprint(&resumed));
    assert_eq!(straight.step_count(), resumed.step_count());
}
