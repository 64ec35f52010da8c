//! Guards the data layout of the two checkpoint payloads (`lab-run` and `specimen`).
//!
//! postcard stores fields in declaration order without names, so a checkpoint written before a
//! field was added, removed, reordered or retyped would decode into garbage or fail with a
//! vague message. The serde shape of each payload type is traced here and compared with the
//! file `tests/data/checkpoint_layout/<kind>.json`, named after the payload kind. When a
//! change to the shape is intended, bump the kind ([`RUN_KIND`] or [`SPECIMEN_KIND`], e.g.
//! `"lab-run-v2"`) so old files are refused with a clear "wrong kind" message, then write the
//! new layout file with `GBDEM_BLESS=1 cargo test --release -p gbdem-run --test checkpoint_layout`.

use std::path::PathBuf;

use serde::de::DeserializeOwned;
use serde_reflection::{Tracer, TracerConfig};

use gbdem_run::lab::{RUN_KIND, RunState};
use gbdem_run::specimen::SPECIMEN_KIND;

/// Trace `T` into `tracer`.
fn trace<T: DeserializeOwned>(tracer: &mut Tracer) {
    tracer
        .trace_simple_type::<T>()
        .unwrap_or_else(|e| panic!("cannot trace {}: {e}", std::any::type_name::<T>()));
}

/// The enums of the engine's `World`, traced on their own.
fn trace_world_enums(tracer: &mut Tracer) {
    use gbdem_engine::models::{flat_joint::ElementBond, parallel_bond::BondStatus};
    trace::<gbdem_engine::BondKind>(tracer);
    trace::<BondStatus>(tracer);
    trace::<gbdem_engine::BreakMode>(tracer);
    trace::<ElementBond>(tracer);
    trace::<gbdem_engine::interactions::PairModel>(tracer);
    trace::<gbdem_engine::TimeStepMode>(tracer);
    trace::<gbdem_engine::DomainExit>(tracer);
    trace::<gbdem_engine::WallShape>(tracer);
}

/// The serde shape of `T` and every type inside it, as pretty JSON (type names sorted).
///
/// Tracing walks only the first variant of an enum it meets inside another type, so every
/// enum in the payload is also traced on its own by `enums`. A new enum makes `registry()`
/// fail with its name: add it there.
fn traced_layout<T: DeserializeOwned>(enums: fn(&mut Tracer)) -> String {
    let mut tracer = Tracer::new(TracerConfig::default());
    trace::<T>(&mut tracer);
    trace_world_enums(&mut tracer);
    enums(&mut tracer);
    let registry = tracer
        .registry()
        .unwrap_or_else(|e| panic!("the traced payload layout is incomplete: {e}"));
    serde_json::to_string_pretty(&registry).unwrap() + "\n"
}

/// Compare the traced layout of `T` with the stored file for `kind` (or write it under
/// `GBDEM_BLESS=1`).
fn check_layout<T: DeserializeOwned>(kind: &str, constant: &str, enums: fn(&mut Tracer)) {
    let file = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/checkpoint_layout")
        .join(format!("{kind}.json"));
    let now = traced_layout::<T>(enums);
    if std::env::var_os("GBDEM_BLESS").is_some() {
        std::fs::create_dir_all(file.parent().unwrap()).unwrap();
        std::fs::write(&file, &now).unwrap();
        return;
    }
    let stored = std::fs::read_to_string(&file).unwrap_or_else(|_| {
        panic!(
            "no stored layout for checkpoint kind \"{kind}\" ({}); if {constant} was bumped on \
             purpose, write it with GBDEM_BLESS=1",
            file.display()
        )
    });
    assert!(
        stored == now,
        "the layout of the \"{kind}\" checkpoint payload changed, so checkpoints written \
         before this change no longer decode as they were written. Bump {constant} (e.g. to \
         \"{kind}-v2\") so old files are refused clearly, then write the new layout file with \
         GBDEM_BLESS=1 (see {}).",
        file.display()
    );
}

#[test]
fn lab_run_checkpoint_layout_is_unchanged_or_its_kind_is_bumped() {
    check_layout::<RunState>(RUN_KIND, "RUN_KIND in gbdem-run/src/state.rs", |t| {
        trace::<gbdem_lab::CrackPlace>(t);
        trace::<gbdem_lab::Phase>(t);
        trace::<gbdem_lab::StopReason>(t);
        trace::<gbdem_lab::TestKind>(t);
    });
}

#[test]
fn specimen_checkpoint_layout_is_unchanged_or_its_kind_is_bumped() {
    check_layout::<gbdem_specimen::Specimen>(
        SPECIMEN_KIND,
        "SPECIMEN_KIND in gbdem-run/src/specimen.rs",
        trace::<gbdem_specimen::Vessel>,
    );
}
