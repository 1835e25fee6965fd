//! Hostile OpenEXR files as environment maps: a map or an error, never a panic, and a map's
//! radiance and densities finite.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    radiant_tests::fuzz_bodies::envmap_exr(data);
});
