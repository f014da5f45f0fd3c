//! The report's plots, each drawn once by a routine generic over the plotters backend and
//! rendered twice: SVG text (inlined in the HTML) and a PNG.
//!
//! The PNG is drawn three times as large and averaged down (`supersample`), so its lines and
//! text are anti-aliased as the SVG's are. Text is set in DejaVu Sans, compiled into the binary (`font/`, Bitstream Vera licence) and
//! registered with plotters' `ab_glyph` backend: the pictures need no system font, so they come
//! out the same on a bare CI machine. Axes are in the units an engineer reads (kN, mm, g, s);
//! the data stay SI everywhere else.

use std::error::Error;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::data::{ExceedanceCurve, Histogram};
use super::error::ReportError;
use super::key::smallest_shown;
use super::rerun::Rerun;
use super::supersample::{FACTOR, Supersampled, downsample};
use super::units::{display, per_1000_label, sig_fixed};
use crate::solver::HistoryRow;

/// DejaVu Sans 2.37 (see `font/LICENSE`).
static FONT: &[u8] = include_bytes!("font/DejaVuSans.ttf");

/// The family name the plots ask plotters for.
const FAMILY: &str = "sans-serif";

/// Pixel size of every plot (the SVGs scale with the page).
pub const SIZE: (u32, u32) = (1200, 720);

/// Colours of the worst and the median case.
const WORST: RGBColor = RGBColor(200, 40, 40);
const MEDIAN: RGBColor = RGBColor(30, 90, 200);
const CURVE: RGBColor = RGBColor(20, 60, 150);
const BAND: RGBColor = RGBColor(120, 160, 230);
const GREY: RGBColor = RGBColor(110, 110, 110);

/// Font sizes, px: title, axis descriptions, tick labels and legends.
const TITLE_PX: u32 = 30;
const AXIS_PX: u32 = 24;
const TICK_PX: u32 = 20;

/// Length of a legend's line sample, px (the text starts 15 px after it).
const LEGEND_MARK_PX: i32 = 30;

/// A drawn plot in both formats.
#[derive(Clone, Debug)]
pub struct Figure {
    /// The file stem: the plot is `NAME.svg` and `NAME.png`.
    pub name: String,
    /// A one-line caption for the HTML.
    pub caption: String,
    /// The SVG document.
    pub svg: String,
    /// The PNG file.
    pub png: Vec<u8>,
}

/// Something that can draw itself on any plotters backend.
pub trait Plot {
    /// Draws the plot on `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), Box<dyn Error>>
    where
        DB::ErrorType: 'static;
}

/// Renders `plot` as SVG and PNG under the file stem `name`.
pub fn render(name: &str, caption: String, plot: &impl Plot) -> Result<Figure, ReportError> {
    static REGISTER: Once = Once::new();
    REGISTER.call_once(|| {
        if plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_err() {
            panic!("the bundled DejaVu Sans is a valid TrueType font");
        }
    });
    let fail = |e: Box<dyn Error>| ReportError::Render { name: name.to_string(), message: e.to_string() };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        plot.draw(&root).map_err(fail)?;
        root.present().map_err(|e| fail(e.into()))?;
    }
    let (w, h) = SIZE;
    let large_size = (w * FACTOR, h * FACTOR);
    let mut large = vec![0u8; (large_size.0 * large_size.1 * 3) as usize];
    {
        let backend = Supersampled::new(BitMapBackend::with_buffer(&mut large, large_size));
        let root = backend.into_drawing_area();
        plot.draw(&root).map_err(fail)?;
        root.present().map_err(|e| fail(e.into()))?;
    }
    let rgb = downsample(&large, SIZE);
    let mut png = Vec::new();
    let mut encoder = png::Encoder::new(&mut png, w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.write_header().and_then(|mut writer| writer.write_image_data(&rgb)).map_err(|e| fail(e.into()))?;
    Ok(Figure { name: name.to_string(), caption, svg, png })
}

fn font(px: u32) -> TextStyle<'static> {
    (FAMILY, px).into_font().into()
}

/// `lo..hi` widened by 3 % on each side (or by 1 where it is empty), so no line sits on a frame.
fn padded(lo: f64, hi: f64) -> std::ops::Range<f64> {
    let pad = if hi > lo { 0.03 * (hi - lo) } else { 1.0f64.max(0.05 * lo.abs()) };
    (lo - pad)..(hi + pad)
}

/// An exceedance plot's chart: a linear level axis and a log axis of exceedances.
type ExceedanceChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, LogCoord<f64>>>;

/// The chart of an exceedance plot: `title` over a level axis from `x_lo` to `x_hi` (the
/// metric `name` in `unit`) and a log axis of exceedances per 1000 landings from `y_min`.
fn exceedance_chart<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, Shift>,
    title: String,
    (name, unit): (&str, &str),
    (x_lo, x_hi): (f64, f64),
    y_min: f64,
) -> Result<ExceedanceChart<'a, DB>, Box<dyn Error>>
where
    DB::ErrorType: 'static,
{
    let y_max = 1000.0 * 1.6;
    let mut chart = ChartBuilder::on(root)
        .caption(title, font(TITLE_PX))
        .margin(20)
        .margin_right(40)
        .x_label_area_size(70)
        .y_label_area_size(100)
        .build_cartesian_2d(padded(x_lo, x_hi), (y_min..y_max).log_scale())?;
    chart
        .configure_mesh()
        .x_desc(format!("{name}, {unit}"))
        .y_desc("exceedances per 1000 landings")
        .axis_desc_style(font(AXIS_PX))
        .label_style(font(TICK_PX))
        .y_label_formatter(&|v| per_1000_label(*v))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    Ok(chart)
}

/// The dashed line at 1 per 1000 landings (where the axis reaches below it) and the legend.
fn finish_exceedance_chart<'a, DB: DrawingBackend + 'a>(
    chart: &mut ExceedanceChart<'a, DB>,
    (x_lo, x_hi): (f64, f64),
    y_min: f64,
) -> Result<(), Box<dyn Error>>
where
    DB::ErrorType: 'static,
{
    if y_min < 1.0 {
        let x = padded(x_lo, x_hi);
        chart
            .draw_series(DashedLineSeries::new([(x.start, 1.0), (x.end, 1.0)], 10, 6, GREY.stroke_width(2)))?
            .label("1 per 1000 landings")
            .legend(|(x, y)| PathElement::new([(x, y), (x + LEGEND_MARK_PX, y)], GREY.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .legend_area_size(LEGEND_MARK_PX + 15)
        .position(SeriesLabelPosition::UpperRight)
        .label_font(font(TICK_PX))
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

/// An exceedance curve on a log axis with its 95 % band, down to the smallest probability the
/// run can show (`key::smallest_shown`), with its 1-in-1000 value marked where the run can estimate it.
pub struct ExceedancePlot<'a> {
    /// The curve, from `exceedance.parquet`.
    pub curve: &'a ExceedanceCurve,
    /// The value exceeded in 1 landing in 1000, SI, if estimable (`key::rare_value`).
    pub one_in_1000: Option<f64>,
}

impl ExceedancePlot<'_> {
    /// (level in display units, exceedances per 1000, band low, band high) per level.
    fn series(&self) -> Vec<(f64, f64, f64, f64)> {
        let (_, _, scale) = display(&self.curve.metric);
        self.curve
            .points
            .iter()
            .map(|p| {
                let (lo, hi) = p.interval;
                (p.level * scale, 1000.0 * p.probability, 1000.0 * lo, 1000.0 * hi)
            })
            .collect()
    }
}

/// The bottom of a log axis of exceedances per 1000 that reaches `smallest`: just below its
/// decade, so that the decade gets its tick label.
fn log_floor(smallest: f64) -> f64 {
    0.9 * 10f64.powf(smallest.log10().floor())
}

impl Plot for ExceedancePlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), Box<dyn Error>>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE)?;
        let (name, unit, scale) = display(&self.curve.metric);
        let series = self.series();
        // The axis ends at the smallest probability the run can show: the band's lower edge
        // beyond it says only that the sample cannot see further, and is cut there.
        let smallest = smallest_shown(self.curve).map_or(1000.0, |p| (1000.0 * p).min(1000.0));
        let y_min = log_floor(smallest);
        let y_max = 1000.0 * 1.6;
        let x_lo = series.first().map_or(0.0, |s| s.0);
        let x_hi = series.last().map_or(1.0, |s| s.0);
        let mut chart = exceedance_chart(root, format!("Exceedances of {name}"), (&name, unit), (x_lo, x_hi), y_min)?;

        let band_source = "95 % interval (exceedance.parquet)";
        let mut band: Vec<(f64, f64)> = series.iter().map(|s| (s.0, s.3.clamp(y_min, y_max))).collect();
        band.extend(series.iter().rev().map(|s| (s.0, s.2.clamp(y_min, y_max))));
        chart
            .draw_series(std::iter::once(Polygon::new(band, BAND.mix(0.35).filled())))?
            .label(band_source)
            .legend(|(x, y)| Rectangle::new([(x, y - 8), (x + LEGEND_MARK_PX, y + 8)], BAND.mix(0.35).filled()));
        chart.draw_series(LineSeries::new(
            series.iter().map(|s| (s.0, s.3.clamp(y_min, y_max))),
            BAND.stroke_width(1),
        ))?;

        // The estimate stops at the first level that no case exceeds, or below the axis; the
        // band's upper edge carries on, as the bound on what the sample cannot show.
        let shown: Vec<(f64, f64)> =
            series.iter().take_while(|s| s.1 > 0.0 && s.1 >= y_min).map(|s| (s.0, s.1)).collect();
        chart
            .draw_series(LineSeries::new(shown, CURVE.stroke_width(3)))?
            .label("exceedances in the campaign")
            .legend(|(x, y)| PathElement::new([(x, y), (x + LEGEND_MARK_PX, y)], CURVE.stroke_width(3)));
        if let Some(v) = self.one_in_1000 {
            let v = v * scale;
            chart.draw_series(DashedLineSeries::new([(v, y_min), (v, 1.0)], 6, 6, WORST.stroke_width(2)))?;
            chart.draw_series(std::iter::once(Circle::new((v, 1.0), 8, WORST.filled())))?;
            let label = format!("1 in 1000: {} {unit}", sig_fixed(v, 4));
            let style = font(TICK_PX + 2).color(&WORST).pos(Pos::new(HPos::Left, VPos::Bottom));
            chart.plotting_area().draw(&(EmptyElement::at((v, 1.0)) + Text::new(label, (12, -12), style)))?;
        }
        finish_exceedance_chart(&mut chart, (x_lo, x_hi), y_min)?;
        Ok(())
    }
}

/// The colours of the compared curves, in the order of the compared values.
const COMPARED_COLOURS: [RGBColor; 8] = [
    RGBColor(20, 60, 150),
    RGBColor(200, 40, 40),
    RGBColor(30, 140, 60),
    RGBColor(150, 80, 170),
    RGBColor(230, 130, 20),
    RGBColor(20, 150, 160),
    RGBColor(120, 90, 40),
    RGBColor(90, 90, 90),
];

/// The exceedance curves of one metric for each value of a compared input, on one log axis,
/// each with the upper edge of its 95 % interval dashed beyond its last exceeded level.
pub struct ComparisonPlot<'a> {
    /// The compared input.
    pub input: &'a str,
    /// Each value's label and curve.
    pub curves: Vec<(String, &'a ExceedanceCurve)>,
}

impl Plot for ComparisonPlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), Box<dyn Error>>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE)?;
        let Some((_, first)) = self.curves.first() else { return Ok(()) };
        let (name, unit, scale) = display(&first.metric);
        let points = || self.curves.iter().flat_map(|(_, c)| c.points.iter());
        let smallest = self.curves.iter().filter_map(|(_, c)| smallest_shown(c)).fold(1.0, f64::min) * 1000.0;
        let y_min = log_floor(smallest);
        let x_lo = points().map(|p| p.level * scale).fold(f64::INFINITY, f64::min);
        let x_hi = points().map(|p| p.level * scale).fold(f64::NEG_INFINITY, f64::max);
        let title = format!("Exceedances of {name} by {}", self.input);
        let mut chart = exceedance_chart(root, title, (&name, unit), (x_lo, x_hi), y_min)?;
        for (k, (label, curve)) in self.curves.iter().enumerate() {
            let colour = COMPARED_COLOURS[k % COMPARED_COLOURS.len()];
            let shown: Vec<(f64, f64)> = curve
                .points
                .iter()
                .take_while(|p| p.probability > 0.0)
                .map(|p| (p.level * scale, 1000.0 * p.probability))
                .collect();
            chart
                .draw_series(LineSeries::new(shown, colour.stroke_width(3)))?
                .label(label.clone())
                .legend(move |(x, y)| PathElement::new([(x, y), (x + LEGEND_MARK_PX, y)], colour.stroke_width(3)));
        }
        finish_exceedance_chart(&mut chart, (x_lo, x_hi), y_min)?;
        Ok(())
    }
}

/// A histogram of one metric, with its median and 99th percentile marked.
pub struct HistogramPlot<'a> {
    /// The binned values.
    pub histogram: &'a Histogram,
    /// The metric's p50 and p99, SI.
    pub marks: [(&'static str, Option<f64>); 2],
    /// Whether the bins hold weights rather than counts.
    pub weighted: bool,
}

impl Plot for HistogramPlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), Box<dyn Error>>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE)?;
        let h = self.histogram;
        let (name, unit, scale) = display(&h.metric);
        let total: f64 = h.bins.iter().sum();
        let share: Vec<f64> = h.bins.iter().map(|b| if total > 0.0 { 100.0 * b / total } else { 0.0 }).collect();
        let (lo, hi) = (h.min * scale, h.max * scale);
        // A single value gets one bar of unit width around it.
        let (lo, hi) = if hi > lo { (lo, hi) } else { (lo - 0.5, hi + 0.5) };
        let width = (hi - lo) / share.len() as f64;
        let top = share.iter().fold(0.0, |a: f64, b| a.max(*b)).max(1e-9) * 1.15;
        let mut chart = ChartBuilder::on(root)
            .caption(format!("Distribution of {name}"), font(TITLE_PX))
            .margin(20)
            .margin_right(40)
            .x_label_area_size(70)
            .y_label_area_size(100)
            .build_cartesian_2d(padded(lo, hi), 0.0..top)?;
        let y_desc = if self.weighted { "weighted share of landings per bin, %" } else { "landings per bin, %" };
        chart
            .configure_mesh()
            .x_desc(format!("{name}, {unit}"))
            .y_desc(y_desc)
            .axis_desc_style(font(AXIS_PX))
            .label_style(font(TICK_PX))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        chart.draw_series(share.iter().enumerate().map(|(k, s)| {
            let x0 = lo + width * k as f64;
            Rectangle::new([(x0, 0.0), (x0 + width, *s)], BAND.filled())
        }))?;
        for ((label, value), color) in self.marks.iter().zip([MEDIAN, WORST]) {
            let Some(v) = value else { continue };
            let v = v * scale;
            chart
                .draw_series(DashedLineSeries::new([(v, 0.0), (v, top)], 10, 6, color.stroke_width(3)))?
                .label(format!("{label} = {} {unit}", sig_fixed(v, 4)))
                .legend(move |(x, y)| PathElement::new([(x, y), (x + LEGEND_MARK_PX, y)], color.stroke_width(3)));
        }
        chart
            .configure_series_labels()
            .legend_area_size(LEGEND_MARK_PX + 15)
            .position(SeriesLabelPosition::UpperLeft)
            .label_font(font(TICK_PX))
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    }
}

/// The legend line of a re-run case.
fn case_label(r: &Rerun) -> String {
    format!("{} case {} (peak ground force {} kN)", r.role, r.row.case_id, sig_fixed(r.stored_peak_n / 1e3, 4))
}

fn case_color(r: &Rerun) -> RGBColor {
    if r.role == "worst" { WORST } else { MEDIAN }
}

/// Lower and upper bound of `f` over the histories of `runs`.
fn bounds(runs: &[Rerun], f: impl Fn(&HistoryRow) -> f64) -> (f64, f64) {
    runs.iter()
        .flat_map(|r| r.outcome.history.iter().map(&f))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)))
}

/// Strut force against stroke for the re-run cases, overlaid.
pub struct LoadStrokePlot<'a> {
    /// The re-run cases.
    pub runs: &'a [Rerun],
}

impl Plot for LoadStrokePlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), Box<dyn Error>>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE)?;
        let x = bounds(self.runs, |h| h.stroke_m * 1e3);
        let y = bounds(self.runs, |h| h.strut_force_n / 1e3);
        let mut chart = ChartBuilder::on(root)
            .caption("Strut force against stroke", font(TITLE_PX))
            .margin(20)
            .margin_right(40)
            .x_label_area_size(70)
            .y_label_area_size(100)
            .build_cartesian_2d(padded(x.0.min(0.0), x.1), padded(y.0.min(0.0), y.1 * 1.15))?;
        chart
            .configure_mesh()
            .x_desc("stroke, mm")
            .y_desc("axial strut force, kN")
            .axis_desc_style(font(AXIS_PX))
            .label_style(font(TICK_PX))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        for r in self.runs {
            let color = case_color(r);
            let points = r.outcome.history.iter().map(|h| (h.stroke_m * 1e3, h.strut_force_n / 1e3));
            chart
                .draw_series(LineSeries::new(points, color.stroke_width(3)))?
                .label(case_label(r))
                .legend(move |(x, y)| PathElement::new([(x, y), (x + LEGEND_MARK_PX, y)], color.stroke_width(3)));
        }
        chart
            .configure_series_labels()
            .legend_area_size(LEGEND_MARK_PX + 15)
            .position(SeriesLabelPosition::UpperLeft)
            .label_font(font(TICK_PX))
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    }
}

/// Ground force, strut force and stroke against time for the re-run cases, one panel each.
pub struct TimeHistoryPlot<'a> {
    /// The re-run cases.
    pub runs: &'a [Rerun],
}

/// A panel of the time-history plot: axis description and the value in display units.
type Panel = (&'static str, fn(&HistoryRow) -> f64);

const PANELS: [Panel; 3] = [
    ("ground force, kN", |h| h.ground_force_n / 1e3),
    ("strut force, kN", |h| h.strut_force_n / 1e3),
    ("stroke, mm", |h| h.stroke_m * 1e3),
];

impl Plot for TimeHistoryPlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), Box<dyn Error>>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE)?;
        let root = root.titled("Time histories of the chosen cases", font(TITLE_PX))?;
        let t = bounds(self.runs, |h| h.t_s);
        let panels = root.split_evenly((PANELS.len(), 1));
        for (k, ((desc, value), area)) in PANELS.iter().zip(&panels).enumerate() {
            let last = k + 1 == PANELS.len();
            let y = bounds(self.runs, value);
            let mut chart = ChartBuilder::on(area)
                .margin(8)
                .margin_right(40)
                .x_label_area_size(if last { 60 } else { 30 })
                .y_label_area_size(100)
                .build_cartesian_2d(0.0..t.1.max(1e-3), padded(y.0.min(0.0), y.1 * 1.1))?;
            let mut mesh = chart.configure_mesh();
            mesh.y_desc(*desc)
                .axis_desc_style(font(AXIS_PX - 2))
                .label_style(font(TICK_PX))
                .y_labels(5)
                .light_line_style(RGBColor(235, 235, 235));
            if last {
                mesh.x_desc("time from tire contact, s");
            }
            mesh.draw()?;
            for r in self.runs {
                let color = case_color(r);
                let points = r.outcome.history.iter().map(|h| (h.t_s, value(h)));
                let series = chart.draw_series(LineSeries::new(points, color.stroke_width(2)))?;
                if k == 0 {
                    series.label(case_label(r)).legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + LEGEND_MARK_PX, y)], color.stroke_width(3))
                    });
                }
            }
            if k == 0 {
                chart
                    .configure_series_labels()
                    .legend_area_size(LEGEND_MARK_PX + 15)
                    .position(SeriesLabelPosition::UpperRight)
                    .label_font(font(TICK_PX - 2))
                    .background_style(WHITE.mix(0.9))
                    .border_style(BLACK)
                    .draw()?;
            }
        }
        Ok(())
    }
}

/// Lines on linear axes: the optimiser's load-stroke curves before and after, its objective
/// against the generation.
pub struct LinePlot {
    /// The title.
    pub title: String,
    /// The horizontal axis's description (with its unit).
    pub x_desc: String,
    /// The vertical axis's description (with its unit).
    pub y_desc: String,
    /// Labelled lines of (x, y) points, in display units; non-finite points are left out.
    pub series: Vec<(String, Vec<(f64, f64)>)>,
}

impl Plot for LinePlot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), Box<dyn Error>>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE)?;
        let finite =
            |s: &Vec<(f64, f64)>| s.iter().copied().filter(|(x, y)| x.is_finite() && y.is_finite()).collect::<Vec<_>>();
        let series: Vec<(&String, Vec<(f64, f64)>)> = self.series.iter().map(|(l, s)| (l, finite(s))).collect();
        let span = |f: fn(&(f64, f64)) -> f64| {
            series
                .iter()
                .flat_map(|(_, s)| s.iter().map(f))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)))
        };
        let (x, y) = (span(|p| p.0), span(|p| p.1));
        let (x, y) = if x.0.is_finite() { (x, y) } else { ((0.0, 1.0), (0.0, 1.0)) };
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, font(TITLE_PX))
            .margin(20)
            .margin_right(40)
            .x_label_area_size(70)
            .y_label_area_size(100)
            .build_cartesian_2d(padded(x.0, x.1), padded(y.0, y.1 + 0.1 * (y.1 - y.0)))?;
        chart
            .configure_mesh()
            .x_desc(&self.x_desc)
            .y_desc(&self.y_desc)
            .axis_desc_style(font(AXIS_PX))
            .label_style(font(TICK_PX))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        for (k, (label, points)) in series.into_iter().enumerate() {
            let colour = [GREY, CURVE, WORST, MEDIAN][k % 4];
            chart
                .draw_series(LineSeries::new(points, colour.stroke_width(3)))?
                .label(label.clone())
                .legend(move |(x, y)| PathElement::new([(x, y), (x + LEGEND_MARK_PX, y)], colour.stroke_width(3)));
        }
        chart
            .configure_series_labels()
            .legend_area_size(LEGEND_MARK_PX + 15)
            .position(SeriesLabelPosition::LowerRight)
            .label_font(font(TICK_PX))
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    }
}
