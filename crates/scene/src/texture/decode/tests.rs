//! Decoding tests: hand-made PNGs in every colour type, the committed JPEG, and hostile bytes
//! (truncated, corrupted, absurd sizes) that must give an error and never a panic.

use super::*;
use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// The JPEG the bitmap plugin scene uses (16 × 16, written by Mitsuba 3's libjpeg writer).
const GRADIENT_JPG: &[u8] =
    include_bytes!("../../../../../tests/scenes/mitsuba-xml/textures/gradient.jpg");
/// The checker PNG of the same scene (8 × 8 RGB, 2 × 2-pixel squares).
const CHECKER_PNG: &[u8] =
    include_bytes!("../../../../../tests/scenes/mitsuba-xml/textures/checker.png");

fn encode_png(
    width: u32,
    height: u32,
    color: png::ColorType,
    depth: png::BitDepth,
    data: &[u8],
) -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, width, height);
        enc.set_color(color);
        enc.set_depth(depth);
        let mut w = enc.write_header().unwrap();
        w.write_image_data(data).unwrap();
    }
    out
}

#[test]
fn rgb_png_samples_come_out_in_file_order() {
    let data = [10, 20, 30, 40, 50, 60];
    let png = encode_png(2, 1, png::ColorType::Rgb, png::BitDepth::Eight, &data);
    let img = decode_image(&png).unwrap();
    assert_eq!(
        (img.width, img.height, img.channels, img.max),
        (2, 1, 3, 255)
    );
    assert_eq!(img.samples, data.map(u16::from));
}

#[test]
fn alpha_is_dropped_not_premultiplied() {
    let rgba = [200, 100, 50, 0, 1, 2, 3, 255];
    let png = encode_png(2, 1, png::ColorType::Rgba, png::BitDepth::Eight, &rgba);
    assert_eq!(decode_image(&png).unwrap().samples, [200, 100, 50, 1, 2, 3]);
    let ya = [77, 0, 99, 128];
    let png = encode_png(
        2,
        1,
        png::ColorType::GrayscaleAlpha,
        png::BitDepth::Eight,
        &ya,
    );
    let img = decode_image(&png).unwrap();
    assert_eq!((img.channels, img.samples.clone()), (1, vec![77, 99]));
}

#[test]
fn sixteen_bit_and_low_bit_greys_decode() {
    let png = encode_png(
        2,
        1,
        png::ColorType::Grayscale,
        png::BitDepth::Sixteen,
        &[0x12, 0x34, 0xFF, 0xFF],
    );
    let img = decode_image(&png).unwrap();
    assert_eq!(
        (img.max, img.samples.clone()),
        (u16::MAX, vec![0x1234, 0xFFFF])
    );
    // 1-bit grey, 8 pixels in one byte: 1010_0000 expands to 255, 0, 255, 0, ...
    let png = encode_png(
        8,
        1,
        png::ColorType::Grayscale,
        png::BitDepth::One,
        &[0b1010_0000],
    );
    let img = decode_image(&png).unwrap();
    assert_eq!(img.samples, [255, 0, 255, 0, 0, 0, 0, 0]);
}

#[test]
fn the_committed_checker_and_jpeg_decode() {
    let checker = decode_image(CHECKER_PNG).unwrap();
    assert_eq!((checker.width, checker.height, checker.channels), (8, 8, 3));
    assert_eq!(&checker.samples[..3], &[230, 120, 40]);
    assert_eq!(&checker.samples[6..9], &[60, 110, 200]);
    let jpg = decode_image(GRADIENT_JPG).unwrap();
    assert_eq!(
        (jpg.width, jpg.height, jpg.channels, jpg.max),
        (16, 16, 3, 255)
    );
    // The gradient was written with red 40 + 200·x/15 along a row: lossy, but close.
    let red_left = f32::from(jpg.samples[0]);
    let red_right = f32::from(jpg.samples[15 * 3]);
    assert!((red_left - 40.0).abs() < 12.0, "{red_left}");
    assert!((red_right - 240.0).abs() < 12.0, "{red_right}");
}

#[test]
fn unknown_and_empty_files_are_refused() {
    assert!(decode_image(b"").unwrap_err().contains("empty"));
    assert!(
        decode_image(b"GIF89a....")
            .unwrap_err()
            .contains("not a PNG or JPEG")
    );
}

/// A PNG signature, an IHDR chunk claiming `width` × `height` and an empty IDAT chunk, written
/// by the `png` encoder (valid CRCs): what a decoder reads before it allocates the image.
fn png_header(width: u32, height: u32) -> Vec<u8> {
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().expect("header into a Vec");
    writer
        .write_chunk(png::chunk::IDAT, &[])
        .expect("chunk into a Vec");
    drop(writer);
    out
}

#[test]
fn absurd_dimensions_are_refused_before_allocating() {
    let e = decode_image(&png_header(1 << 20, 1 << 20)).unwrap_err();
    assert!(e.contains("pixels"), "{e}");
    // A header that fits but no image data: corrupt, not a panic.
    let e = decode_image(&png_header(4, 4)).unwrap_err();
    assert!(e.contains("corrupt PNG"), "{e}");
}

#[test]
fn truncated_files_are_errors() {
    for cut in [9, 20, CHECKER_PNG.len() / 2, CHECKER_PNG.len() - 16] {
        assert!(
            decode_image(&CHECKER_PNG[..cut]).is_err(),
            "PNG cut at {cut}"
        );
    }
    for cut in [3, 30, GRADIENT_JPG.len() / 2] {
        assert!(
            decode_image(&GRADIENT_JPG[..cut]).is_err(),
            "JPEG cut at {cut}"
        );
    }
}

/// Fuzz-style replay: thousands of deterministic corruptions of both files decode or fail,
/// never panic, and whatever decodes keeps the invariants of [`DecodedImage`].
#[test]
fn corrupted_files_never_panic() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(0x2545_F491_4F6C_DD1D);
    let mut next = move || rng.next_u64();
    for original in [CHECKER_PNG, GRADIENT_JPG] {
        for _ in 0..1500 {
            let mut bytes = original.to_vec();
            for _ in 0..1 + next() % 4 {
                let i = (next() % bytes.len() as u64) as usize;
                bytes[i] = next() as u8;
            }
            if next() % 4 == 0 {
                bytes.truncate((next() % bytes.len() as u64) as usize);
            }
            if let Ok(img) = decode_image(&bytes) {
                let n = img.width as usize * img.height as usize * img.channels as usize;
                assert_eq!(img.samples.len(), n);
                assert!(img.samples.iter().all(|&s| s <= img.max));
            }
        }
    }
}
