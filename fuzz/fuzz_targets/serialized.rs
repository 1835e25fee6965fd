//! Hostile Mitsuba `serialized` meshes, read directly and through a scene: a mesh or an error
//! saying what is wrong, never a panic or an allocation the bytes do not justify.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    radiant_tests::fuzz_bodies::serialized(data);
});
