//! Hostile OBJ and MTL files (split at the first NUL byte), loaded in memory through a fixed
//! scene file: a scene or an error naming the file, never a panic.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    radiant_tests::fuzz_bodies::obj_mtl(data);
});
