//! The course figure (the paper's Fig. 8): the terrain profile, the gait in use along the distance for
//! one run per method, and their CoT and STB over time.

use std::path::Path;

use quadgait_gait_core::GaitId;
use plotters::coord::Shift;
use plotters::prelude::*;
use quadgait_experiments::strategy::{CourseOutcome, CourseSample};
use quadgait_model::{Terrain, TerrainSpec};

use super::sweep::GAIT_COLORS;
use super::{format_of, register_font, Format, PlotError};

const METHOD_COLORS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(127, 127, 127),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(44, 160, 44),
    RGBColor(23, 190, 207),
    RGBColor(188, 189, 34),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
];

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, terrain: &Terrain, runs: &[&CourseOutcome], title: &str) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let areas = root.split_evenly((4, 1));
    let x_end = terrain.course_end().unwrap_or(10.0) + 0.5;
    let x_start = -0.5;
    // Terrain profile.
    let z_max = (0..=100).map(|i| terrain.height(x_start + (x_end - x_start) * i as f64 / 100.0, 0.0)).fold(0.0f64, f64::max) + 0.3;
    let mut chart = ChartBuilder::on(&areas[0])
        .caption(title, ("sans-serif", 22))
        .margin(8)
        .x_label_area_size(25)
        .y_label_area_size(55)
        .build_cartesian_2d(x_start..x_end, -0.1..z_max)
        .map_err(|e| e.to_string())?;
    chart.configure_mesh().x_desc("distance x [m]").y_desc("ground [m]").label_style(("sans-serif", 13)).draw().map_err(|e| e.to_string())?;
    chart
        .draw_series(AreaSeries::new((0..=200).map(|i| { let x = x_start + (x_end - x_start) * i as f64 / 200.0; (x, terrain.height(x, 0.0)) }), -0.1, RGBColor(180, 160, 120).mix(0.6)))
        .map_err(|e| e.to_string())?;
    // Gait along the distance, one band per method.
    let mut bands = ChartBuilder::on(&areas[1])
        .margin(8)
        .x_label_area_size(25)
        .y_label_area_size(55)
        .build_cartesian_2d(x_start..x_end, 0.0..runs.len() as f64)
        .map_err(|e| e.to_string())?;
    bands.configure_mesh().x_desc("distance x [m]").y_labels(0).disable_y_mesh().label_style(("sans-serif", 12)).draw().map_err(|e| e.to_string())?;
    for (row, run) in runs.iter().enumerate() {
        for w in run.samples.windows(2) {
            let color = GAIT_COLORS[w[0].gait.index()];
            bands
                .draw_series([Rectangle::new([(w[0].x, row as f64 + 0.15), (w[1].x.max(w[0].x + 1e-3), row as f64 + 0.85)], color.filled())])
                .map_err(|e| e.to_string())?;
        }
    }
    // Each band's method, written on its left end.
    bands
        .draw_series(runs.iter().enumerate().map(|(row, r)| Text::new(r.method.to_string(), (x_start + 0.05, row as f64 + 0.62), ("sans-serif", 13).into_font().color(&BLACK))))
        .map_err(|e| e.to_string())?;
    for gait in GaitId::ALL {
        let color = GAIT_COLORS[gait.index()];
        bands.draw_series(std::iter::empty::<Circle<(f64, f64), i32>>()).map_err(|e| e.to_string())?.label(gait.name()).legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 15, y + 5)], color.filled()));
    }
    bands.configure_series_labels().position(SeriesLabelPosition::UpperRight).background_style(WHITE.mix(0.9)).border_style(BLACK).label_font(("sans-serif", 12)).draw().map_err(|e| e.to_string())?;
    // CoT and STB over time.
    let t_end = runs.iter().flat_map(|r| r.samples.last()).map(|s| s.t).fold(1.0f64, f64::max);
    for (k, (label, pick)) in [("CoT", 0usize), ("STB", 1usize)].iter().enumerate() {
        let value = |s: &CourseSample| if *pick == 0 { s.cot } else { s.stb };
        let y_max = runs.iter().flat_map(|r| r.samples.iter().map(value)).filter(|v| v.is_finite()).fold(0.1f64, f64::max).min(3.0) * 1.1;
        let mut c = ChartBuilder::on(&areas[2 + k])
            .margin(8)
            .x_label_area_size(25)
            .y_label_area_size(55)
            .build_cartesian_2d(0.0..t_end, 0.0..y_max)
            .map_err(|e| e.to_string())?;
        c.configure_mesh().x_desc("time [s]").y_desc(*label).label_style(("sans-serif", 13)).draw().map_err(|e| e.to_string())?;
        for (i, run) in runs.iter().enumerate() {
            let color = METHOD_COLORS[i % METHOD_COLORS.len()];
            c.draw_series(LineSeries::new(run.samples.iter().filter(|s| value(s) > 0.0 && value(s).is_finite()).map(|s| (s.t, value(s).min(y_max))), color.stroke_width(2)))
                .map_err(|e| e.to_string())?
                .label(run.method.to_string())
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], color.stroke_width(2)));
        }
        c.configure_series_labels().position(SeriesLabelPosition::UpperRight).background_style(WHITE.mix(0.8)).border_style(BLACK).label_font(("sans-serif", 11)).draw().map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| e.to_string())
}

/// Writes the course figure for `runs` (one per method) on `course` to `path` (.png or .svg).
pub fn course_figure(course: &TerrainSpec, runs: &[&CourseOutcome], path: &Path, title: &str) -> Result<(), PlotError> {
    register_font();
    let terrain = Terrain::new(course);
    let size = (1400, 1300);
    match format_of(path)? {
        Format::Png => draw(&BitMapBackend::new(path, size).into_drawing_area(), &terrain, runs, title),
        Format::Svg => draw(&SVGBackend::new(path, size).into_drawing_area(), &terrain, runs, title),
    }
    .map_err(|reason| PlotError::new(path, reason))
}
