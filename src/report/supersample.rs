//! Anti-aliased PNGs: the plot is drawn on a bitmap `FACTOR` times as large in each direction,
//! through a backend that scales every coordinate, stroke width and font size, and each
//! `FACTOR` x `FACTOR` block of pixels is then averaged into one (a box filter).
//!
//! plotters' bitmap backend draws every line and polygon edge without anti-aliasing; this
//! gives the PNG the smooth edges of the SVG without a second renderer (resvg and its font
//! stack would add about 70 crates to the build).

use plotters::prelude::*;
use plotters::style::FontDesc;
use plotters_backend::{BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind};

/// Pixels per PNG pixel along each axis.
pub const FACTOR: u32 = 3;

/// A backend of the plot's size that draws on `inner`, `FACTOR` times as large.
pub struct Supersampled<DB> {
    inner: DB,
}

impl<DB: DrawingBackend> Supersampled<DB> {
    /// Draws on `inner`, whose size must be `FACTOR` times the plot's.
    pub fn new(inner: DB) -> Self {
        Supersampled { inner }
    }
}

/// The centre of plot pixel `p` on the large bitmap.
fn up((x, y): BackendCoord) -> BackendCoord {
    let k = FACTOR as i32;
    (x * k + k / 2, y * k + k / 2)
}

/// A style with its stroke `FACTOR` times as wide.
struct Wide<'a, S>(&'a S);

impl<S: BackendStyle> BackendStyle for Wide<'_, S> {
    fn color(&self) -> BackendColor {
        self.0.color()
    }
    fn stroke_width(&self) -> u32 {
        self.0.stroke_width() * FACTOR
    }
}

impl<DB: DrawingBackend> DrawingBackend for Supersampled<DB> {
    type ErrorType = DB::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        let (w, h) = self.inner.get_size();
        (w / FACTOR, h / FACTOR)
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        self.inner.present()
    }

    fn draw_pixel(&mut self, p: BackendCoord, color: BackendColor) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let k = FACTOR as i32;
        self.inner.draw_rect((p.0 * k, p.1 * k), (p.0 * k + k - 1, p.1 * k + k - 1), &color, true)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        self.inner.draw_path([up(from), up(to)], &Wide(style))
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        if fill {
            let k = FACTOR as i32;
            let (x0, y0) = (upper_left.0 * k, upper_left.1 * k);
            let (x1, y1) = (bottom_right.0 * k + k - 1, bottom_right.1 * k + k - 1);
            self.inner.draw_rect((x0, y0), (x1, y1), style, true)
        } else {
            let (a, b) = (upper_left, bottom_right);
            self.draw_path([a, (b.0, a.1), b, (a.0, b.1), a], style)
        }
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        self.inner.draw_path(path.into_iter().map(up), &Wide(style))
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        self.inner.draw_circle(up(center), radius * FACTOR, &Wide(style), fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        self.inner.fill_polygon(vert.into_iter().map(up), style)
    }

    fn draw_text<T: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &T,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        // The same font at FACTOR times the size; its layout (and so the plot's) is unchanged,
        // as `estimate_text_size` still measures the style as given.
        let font =
            FontDesc::new(style.family(), style.size() * f64::from(FACTOR), style.style()).transform(style.transform());
        let large = TextStyle { font, color: style.color(), pos: style.anchor() };
        let k = FACTOR as i32;
        self.inner.draw_text(text, &large, (pos.0 * k, pos.1 * k))
    }
}

/// The RGB image `large` (`FACTOR` times `width` x `height`) averaged down to `width` x `height`.
pub fn downsample(large: &[u8], (width, height): (u32, u32)) -> Vec<u8> {
    let k = FACTOR as usize;
    let (w, h) = (width as usize, height as usize);
    let mut out = vec![0u8; w * h * 3];
    for y in 0..h {
        for x in 0..w {
            for c in 0..3 {
                let mut sum = 0u32;
                for dy in 0..k {
                    let row = (y * k + dy) * w * k;
                    for dx in 0..k {
                        sum += u32::from(large[(row + x * k + dx) * 3 + c]);
                    }
                }
                let n = (k * k) as u32;
                out[(y * w + x) * 3 + c] = ((sum + n / 2) / n) as u8;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_block_averages_to_one_pixel() {
        let n = (FACTOR * FACTOR) as usize;
        // One large pixel in nine is black, the rest white: 255 * 8 / 9 = 226.7.
        let mut large = vec![255u8; n * 3];
        large[..3].fill(0);
        assert_eq!(downsample(&large, (1, 1)), vec![227; 3]);
    }
}
