//! Replays every fuzz-corpus input through its target's body on the stable toolchain.

use radiant_tests::corpus::corpus_inputs;
use radiant_tests::fuzz_bodies;

fn replay(target: &str, body: fn(&[u8])) {
    for (name, bytes) in corpus_inputs(target) {
        let result = std::panic::catch_unwind(|| body(&bytes));
        assert!(result.is_ok(), "{target}: corpus input {name} panicked");
    }
}

#[test]
fn discrete_distribution_corpus() {
    replay("discrete_distribution", fuzz_bodies::discrete_distribution);
}

#[test]
fn scene_toml_corpus() {
    replay("scene_toml", fuzz_bodies::scene_toml);
}

#[test]
fn obj_mtl_corpus() {
    replay("obj_mtl", fuzz_bodies::obj_mtl);
}

#[test]
fn mitsuba_xml_corpus() {
    replay("mitsuba_xml", fuzz_bodies::mitsuba_xml);
}

#[test]
fn envmap_exr_corpus() {
    replay("envmap_exr", fuzz_bodies::envmap_exr);
}

#[test]
fn serialized_corpus() {
    replay("serialized", fuzz_bodies::serialized);
}
