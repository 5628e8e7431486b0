//! What a written figure must be for a reader: a PNG that decodes to a plot-sized image with something
//! drawn on it, or an SVG document with drawn elements, not a file of the right name.

use std::path::Path;

/// Panics unless `path` is a figure a reader can use: a PNG of at least 400 × 300 pixels whose pixels
/// are not one flat colour (at least 1 % differ from the background, in at least 8 colours), or an SVG
/// with at least 20 drawn elements and some text.
pub fn assert_figure(path: &Path) {
    let name = path.display();
    match path.extension().and_then(|e| e.to_str()) {
        Some("png") => {
            let image = image::open(path).unwrap_or_else(|e| panic!("{name}: not a readable PNG: {e}")).to_rgb8();
            let (w, h) = image.dimensions();
            assert!(w >= 400 && h >= 300, "{name}: {w} × {h} pixels");
            let background = *image.get_pixel(0, 0);
            let drawn = image.pixels().filter(|p| **p != background).count();
            let mut colours: Vec<[u8; 3]> = image.pixels().map(|p| p.0).collect();
            colours.sort_unstable();
            colours.dedup();
            assert!(drawn as f64 >= 0.01 * f64::from(w * h), "{name}: {drawn} of {} pixels drawn", w * h);
            assert!(colours.len() >= 8, "{name}: {} colours", colours.len());
        }
        Some("svg") => {
            let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(text.contains("<svg") && text.trim_end().ends_with("</svg>"), "{name}: not an SVG document");
            let drawn = ["<path", "<polyline", "<line", "<rect", "<circle", "<polygon"].iter().map(|t| text.matches(t).count()).sum::<usize>();
            assert!(drawn >= 20, "{name}: {drawn} drawn elements");
            assert!(text.contains("<text"), "{name}: no text (axes, labels)");
        }
        other => panic!("{name}: not a figure ({other:?})"),
    }
}
