//! Hostile Mitsuba XML scenes, loaded in memory strictly and leniently: a scene or an error
//! naming the file, never a panic.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    radiant_tests::fuzz_bodies::mitsuba_xml(data);
});
