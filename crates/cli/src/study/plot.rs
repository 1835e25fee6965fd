//! The study's pictures: relMSE against time on log–log axes, and a labelled grid of the
//! equal-time images. Drawn with plotters into an RGB buffer (text with ab_glyph and the DejaVu
//! Sans font embedded by the `dejavu` crate, so no system font is needed), written as PNG.

use plotters::prelude::*;
use radiant_render::output::RgbImage;
use radiant_render::output::atomic::write_atomically;
use radiant_render::output::png::srgb8_bytes;
use std::path::Path;
use std::sync::Once;

/// The font family every text of the pictures uses.
const FONT: &str = "sans-serif";

/// Line colours, one per strategy (cycled).
const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// Registers the embedded font once per process.
fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // DejaVu Sans is a valid TrueType font; registration only fails on invalid bytes.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
    });
}

fn plot_error(e: impl std::fmt::Display) -> String {
    format!("cannot draw the study's plot: {e}")
}

/// Draws relMSE against seconds (log–log), one line per `(name, points)`, with a dashed
/// slope −1 guide, to the PNG `path`.
pub fn convergence_plot(path: &Path, series: &[(String, Vec<(f64, f64)>)]) -> Result<(), String> {
    register_font();
    let (width, height) = (960u32, 640u32);
    let mut buffer = vec![0u8; (width * height * 3) as usize];
    let all: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|(_, p)| p.iter().copied())
        .filter(|&(x, y)| x > 0.0 && y > 0.0 && x.is_finite() && y.is_finite())
        .collect();
    if all.is_empty() {
        return Err("no positive (seconds, relMSE) points to plot".to_owned());
    }
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in &all {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    let (x0, x1, y0, y1) = (x0 / 1.5, x1 * 1.5, y0 / 1.5, y1 * 1.5);
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let mut chart = ChartBuilder::on(&root)
            .caption("relMSE against render time", (FONT, 26))
            .margin(20)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .x_desc("seconds")
            .y_desc("relMSE")
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 17))
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .x_label_formatter(&|v| short_number(*v))
            .x_labels(8)
            .draw()
            .map_err(plot_error)?;
        for (i, (name, points)) in series.iter().enumerate() {
            let colour = COLOURS[i % COLOURS.len()];
            chart
                .draw_series(LineSeries::new(
                    points.iter().copied(),
                    colour.stroke_width(2),
                ))
                .map_err(plot_error)?
                .label(name.as_str())
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 24, y)], colour.stroke_width(2))
                });
            chart
                .draw_series(points.iter().map(|&p| Circle::new(p, 3, colour.filled())))
                .map_err(plot_error)?;
        }
        // The guide: relMSE ∝ 1/seconds through the first series' first point.
        if let Some(&(gx, gy)) = series.first().and_then(|(_, p)| p.first()) {
            let guide = [(x0, gy * gx / x0), (x1, gy * gx / x1)];
            chart
                .draw_series(DashedLineSeries::new(
                    guide,
                    6,
                    4,
                    BLACK.mix(0.5).stroke_width(1),
                ))
                .map_err(plot_error)?
                .label("slope −1")
                .legend(|(x, y)| PathElement::new([(x, y), (x + 24, y)], BLACK.mix(0.5)));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font((FONT, 15))
            .draw()
            .map_err(plot_error)?;
        root.present().map_err(plot_error)?;
    }
    write_rgb8_png(path, width, height, &buffer)
}

/// `v` with at most 3 decimals and no trailing zeros, e.g. `0.25`, `2`.
fn short_number(v: f64) -> String {
    let text = format!("{v:.3}");
    text.trim_end_matches('0').trim_end_matches('.').to_owned()
}

/// Lays out `images` (each with a label) in a grid of at most 3 columns, scaled up by an
/// integer factor to at least 240 pixels wide, with the label above each, to the PNG `path`.
pub fn image_grid(path: &Path, images: &[(String, &RgbImage)]) -> Result<(), String> {
    register_font();
    let Some((_, first)) = images.first() else {
        return Err("no images for the grid".to_owned());
    };
    let scale = 240u32.div_ceil(first.width).max(1);
    let (tile_w, tile_h) = (first.width * scale, first.height * scale);
    let (pad, label_h) = (8u32, 28u32);
    let columns = (images.len() as u32).min(3);
    let rows = (images.len() as u32).div_ceil(columns);
    let width = columns * (tile_w + pad) + pad;
    let height = rows * (tile_h + label_h + pad) + pad;
    let mut buffer = vec![255u8; (width * height * 3) as usize];
    for (i, (_, image)) in images.iter().enumerate() {
        let (col, row) = (i as u32 % columns, i as u32 / columns);
        let (left, top) = (
            pad + col * (tile_w + pad),
            pad + row * (tile_h + label_h + pad) + label_h,
        );
        let bytes = srgb8_bytes(image, 0.0);
        for y in 0..tile_h.min(image.height * scale) {
            for x in 0..tile_w.min(image.width * scale) {
                let src = ((y / scale) * image.width + x / scale) as usize * 3;
                let dst = (((top + y) * width + left + x) * 3) as usize;
                buffer[dst..dst + 3].copy_from_slice(&bytes[src..src + 3]);
            }
        }
    }
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (width, height)).into_drawing_area();
        for (i, (label, _)) in images.iter().enumerate() {
            let (col, row) = (i as u32 % columns, i as u32 / columns);
            let (left, top) = (
                pad + col * (tile_w + pad),
                pad + row * (tile_h + label_h + pad),
            );
            root.draw(&Text::new(
                label.clone(),
                (left as i32, top as i32 + 4),
                (FONT, 17).into_font().color(&BLACK),
            ))
            .map_err(plot_error)?;
        }
        root.present().map_err(plot_error)?;
    }
    write_rgb8_png(path, width, height, &buffer)
}

/// Writes 8-bit RGB bytes (already sRGB-encoded) as a PNG, atomically.
fn write_rgb8_png(path: &Path, width: u32, height: u32, rgb: &[u8]) -> Result<(), String> {
    write_atomically(path, |writer| -> Result<(), png::EncodingError> {
        let mut encoder = png::Encoder::new(writer, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut png = encoder.write_header()?;
        png.write_image_data(rgb)?;
        png.finish()
    })
    .map_err(|e| e.to_string())
}
