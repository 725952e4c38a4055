//! Rasterises a figure's SVG to PNG with resvg.
//!
//! The SVG names the generic `sans-serif` family; here it is bound to DejaVu
//! Sans, compiled into the binary (the `dejavu` crate), so the PNG looks the
//! same on every machine and needs no system fonts.

use super::PlotError;

/// The PNG's width, px: twice a one-column figure, for a crisp image.
const WIDTH: f32 = 1920.0;

/// The PNG image of the SVG document `svg`.
pub fn render(svg: &str) -> Result<Vec<u8>, PlotError> {
    let fail = |reason: String| PlotError::Render {
        what: "the PNG".into(),
        reason,
    };
    let mut fonts = resvg::usvg::fontdb::Database::new();
    fonts.load_font_data(dejavu::sans::regular().to_vec());
    fonts.set_sans_serif_family("DejaVu Sans");
    let mut options = resvg::usvg::Options {
        font_family: "DejaVu Sans".into(),
        ..Default::default()
    };
    *options.fontdb_mut() = fonts;
    let tree = resvg::usvg::Tree::from_str(svg, &options).map_err(|e| fail(e.to_string()))?;
    let scale = WIDTH / tree.size().width();
    let size = tree
        .size()
        .to_int_size()
        .scale_by(scale)
        .ok_or_else(|| fail("zero size".into()))?;
    let mut pixmap =
        resvg::tiny_skia::Pixmap::new(size.width(), size.height()).ok_or_else(|| {
            fail(format!(
                "cannot allocate {}x{} px",
                size.width(),
                size.height()
            ))
        })?;
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap.encode_png().map_err(|e| fail(e.to_string()))
}
