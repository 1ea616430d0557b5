//! Charts of a run over time, as SVG (plotters' SVG backend without font features, like
//! [`plot`](crate::plot)): the timeline of frame sets (latency bars coloured by action, one
//! health strip per camera), the latency histogram, and the ground-truth minimum distance
//! over time.

use plotters::prelude::*;

use crate::error::{Result, VizError};

/// Width of every run chart, pixels.
pub const RUN_PLOT_WIDTH: u32 = 960;

/// One frame set as the charts see it.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameSample {
    /// Capture time, seconds.
    pub t: f64,
    /// The replanner's action (`kept`, `replanned`, `stopped`, `waiting`, `resumed`,
    /// `arrived`).
    pub action: String,
    /// Frame arrival to decision, seconds.
    pub latency_s: f64,
    /// Per camera: whether its frame was healthy.
    pub healthy: Vec<bool>,
    /// Ground-truth smallest robot–obstacle distance until the next frame set, metres.
    pub truth_distance: Option<f64>,
}

/// The colour of an action, as `#rrggbb` (also used by the HTML report).
pub fn action_color(action: &str) -> [u8; 3] {
    match action {
        "kept" => [60, 170, 90],
        "replanned" => [40, 110, 255],
        "stopped" => [220, 30, 30],
        "waiting" => [240, 150, 0],
        "resumed" => [150, 60, 210],
        "creeping" => [190, 170, 30],
        "arrived" => [0, 140, 150],
        _ => [120, 120, 120],
    }
}

/// The actions in legend order.
pub const ACTIONS: [&str; 7] = [
    "kept",
    "replanned",
    "stopped",
    "waiting",
    "resumed",
    "creeping",
    "arrived",
];

fn rgb(c: [u8; 3]) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}

fn err(what: &'static str) -> impl Fn(String) -> VizError {
    move |message| VizError::Plot {
        what: what.into(),
        message,
    }
}

/// The median frame period (the bar width), at least a millisecond.
fn period(frames: &[FrameSample]) -> f64 {
    let mut d: Vec<f64> = frames.windows(2).map(|w| w[1].t - w[0].t).collect();
    d.sort_by(f64::total_cmp);
    d.get(d.len() / 2).copied().unwrap_or(0.033).max(1e-3)
}

fn time_range(frames: &[FrameSample]) -> std::ops::Range<f64> {
    let p = period(frames);
    let t0 = frames.first().map_or(0.0, |f| f.t);
    let t1 = frames.last().map_or(1.0, |f| f.t) + p;
    t0..t1.max(t0 + p)
}

/// Width (pixels) of the timeline's key column.
const KEY_WIDTH: u32 = 120;

/// The timeline: latency per frame set as bars coloured by action (with a key of the actions
/// that occur in a column of its own, never over a bar) above, when given, a strip of the
/// truth-knowing baseline's actions (`(t, action)` per decision, coloured alike) and one strip
/// per camera, red where its frame was unhealthy.
pub fn timeline_svg(
    frames: &[FrameSample],
    cameras: &[&str],
    baseline: Option<&[(f64, &str)]>,
) -> Result<String> {
    let e = err("timeline");
    let strip = 22u32;
    let rows = cameras.len() + usize::from(baseline.is_some());
    let height = 360 + strip * rows as u32;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (RUN_PLOT_WIDTH, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|x| e(x.to_string()))?;
        let (top, bottom) = root.split_vertically(340);
        let p = period(frames);
        let mut tr = time_range(frames);
        if let Some(&(t_last, _)) = baseline.and_then(|b| b.last()) {
            tr.end = tr.end.max(t_last + p);
        }
        let max_ms = frames.iter().map(|f| f.latency_s * 1e3).fold(1.0, f64::max);
        // The key has its own column to the right: it never covers a bar.
        let (plot, key) = top.split_horizontally(RUN_PLOT_WIDTH - KEY_WIDTH);
        let mut chart = ChartBuilder::on(&plot)
            .caption(
                "latency per frame set, coloured by action",
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(32)
            .y_label_area_size(56)
            .build_cartesian_2d(tr.clone(), 0.0..max_ms * 1.1)
            .map_err(|x| e(x.to_string()))?;
        chart
            .configure_mesh()
            .x_desc("t [s]")
            .y_desc("latency [ms]")
            .draw()
            .map_err(|x| e(x.to_string()))?;
        let mut row = 0;
        for action in ACTIONS {
            let in_baseline = baseline.is_some_and(|b| b.iter().any(|(_, a)| *a == action));
            if !frames.iter().any(|f| f.action == action) && !in_baseline {
                continue;
            }
            let c = rgb(action_color(action));
            chart
                .draw_series(frames.iter().filter(|f| f.action == action).map(|f| {
                    Rectangle::new([(f.t, 0.0), (f.t + p * 0.9, f.latency_s * 1e3)], c.filled())
                }))
                .map_err(|x| e(x.to_string()))?;
            let y = 44 + 20 * row;
            key.draw(&Rectangle::new([(4, y - 5), (16, y + 5)], c.filled()))
                .map_err(|x| e(x.to_string()))?;
            key.draw(&Text::new(action, (22, y - 7), ("sans-serif", 13)))
                .map_err(|x| e(x.to_string()))?;
            row += 1;
        }
        // The baseline's strip, then the camera health strips, aligned with the chart's
        // plotting area.
        let n = rows.max(1) as f64;
        let mut strips = ChartBuilder::on(&bottom)
            .margin_left(12)
            .margin_right(12 + KEY_WIDTH)
            .y_label_area_size(56)
            .build_cartesian_2d(tr.clone(), 0.0..n)
            .map_err(|x| e(x.to_string()))?;
        if let Some(b) = baseline {
            let y = n;
            strips
                .draw_series(b.iter().enumerate().map(|(i, (t, action))| {
                    let t1 = b.get(i + 1).map_or(t + p, |next| next.0);
                    let c = rgb(action_color(action));
                    Rectangle::new([(*t, y - 0.85), (t1.min(tr.end), y - 0.15)], c.filled())
                }))
                .map_err(|x| e(x.to_string()))?;
            strips
                .draw_series(std::iter::once(Text::new(
                    "knowing the obstacles".to_string(),
                    (strips.x_range().start, y - 0.3),
                    ("sans-serif", 13).into_font().color(&BLACK),
                )))
                .map_err(|x| e(x.to_string()))?;
        }
        let first_camera_row = usize::from(baseline.is_some());
        for (k, name) in cameras.iter().enumerate() {
            let y = n - (k + first_camera_row) as f64;
            strips
                .draw_series(frames.iter().map(|f| {
                    let ok = f.healthy.get(k).copied().unwrap_or(true);
                    let c = if ok { RGBColor(210, 230, 210) } else { RED };
                    Rectangle::new([(f.t, y - 0.85), (f.t + p, y - 0.15)], c.filled())
                }))
                .map_err(|x| e(x.to_string()))?;
            strips
                .draw_series(std::iter::once(Text::new(
                    name.to_string(),
                    (strips.x_range().start, y - 0.3),
                    ("sans-serif", 13).into_font().color(&BLACK),
                )))
                .map_err(|x| e(x.to_string()))?;
        }
        root.present().map_err(|x| e(x.to_string()))?;
    }
    Ok(svg)
}

/// A histogram of `values`: `⌈√n⌉` equal bins (5 to 30) from 0 to just past the largest
/// value; returns the bin edges (one more than the bins) and the count per bin (negative
/// values count in the first).
pub fn histogram(values: &[f64]) -> (Vec<f64>, Vec<usize>) {
    let n = values.len();
    let bins = ((n as f64).sqrt().ceil() as usize).clamp(5, 30);
    let hi = values.iter().copied().fold(0.0, f64::max).max(1e-9) * 1.0001;
    let width = hi / bins as f64;
    let mut counts = vec![0; bins];
    for v in values {
        let b = ((v.max(0.0) / width) as usize).min(bins - 1);
        counts[b] += 1;
    }
    let edges = (0..=bins).map(|k| k as f64 * width).collect();
    (edges, counts)
}

/// The latency histogram (milliseconds; one bar per bin of [`histogram`]).
pub fn latency_histogram_svg(latencies_s: &[f64]) -> Result<String> {
    let e = err("latency histogram");
    let ms: Vec<f64> = latencies_s.iter().map(|l| l * 1e3).collect();
    let (edges, counts) = histogram(&ms);
    let top = counts.iter().copied().max().unwrap_or(1).max(1) as f64;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (RUN_PLOT_WIDTH, 360)).into_drawing_area();
        root.fill(&WHITE).map_err(|x| e(x.to_string()))?;
        let x1 = edges.last().copied().unwrap_or(1.0);
        let mut chart = ChartBuilder::on(&root)
            .caption("latency per frame set", ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(32)
            .y_label_area_size(56)
            .build_cartesian_2d(0.0..x1, 0.0..top * 1.1)
            .map_err(|x| e(x.to_string()))?;
        chart
            .configure_mesh()
            .x_desc("latency [ms]")
            .y_desc("frame sets")
            .draw()
            .map_err(|x| e(x.to_string()))?;
        chart
            .draw_series(counts.iter().enumerate().map(|(k, &c)| {
                Rectangle::new(
                    [(edges[k], 0.0), (edges[k + 1], c as f64)],
                    RGBColor(40, 110, 255).filled(),
                )
            }))
            .map_err(|x| e(x.to_string()))?;
        root.present().map_err(|x| e(x.to_string()))?;
    }
    Ok(svg)
}

/// The ground-truth minimum robot–obstacle distance over time (frame sets without a value are
/// left out); `collision_at` is marked with a red vertical line.
pub fn distance_svg(frames: &[FrameSample], collision_at: Option<f64>) -> Result<String> {
    let e = err("distance");
    let points: Vec<(f64, f64)> = frames
        .iter()
        .filter_map(|f| f.truth_distance.map(|d| (f.t, d)))
        .collect();
    let top = points.iter().map(|p| p.1).fold(0.05, f64::max) * 1.1;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (RUN_PLOT_WIDTH, 360)).into_drawing_area();
        root.fill(&WHITE).map_err(|x| e(x.to_string()))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "ground truth: smallest robot-obstacle distance",
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(32)
            .y_label_area_size(56)
            .build_cartesian_2d(time_range(frames), 0.0..top)
            .map_err(|x| e(x.to_string()))?;
        chart
            .configure_mesh()
            .x_desc("t [s]")
            .y_desc("distance [m]")
            .draw()
            .map_err(|x| e(x.to_string()))?;
        chart
            .draw_series(LineSeries::new(
                points,
                RGBColor(0, 140, 150).stroke_width(2),
            ))
            .map_err(|x| e(x.to_string()))?;
        if let Some(t) = collision_at {
            chart
                .draw_series(LineSeries::new([(t, 0.0), (t, top)], RED.stroke_width(2)))
                .map_err(|x| e(x.to_string()))?;
        }
        root.present().map_err(|x| e(x.to_string()))?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frames() -> Vec<FrameSample> {
        (0..30)
            .map(|k| FrameSample {
                t: k as f64 / 30.0,
                action: if (9..15).contains(&k) {
                    "stopped"
                } else {
                    "kept"
                }
                .into(),
                latency_s: 0.005 + 0.001 * (k % 5) as f64,
                healthy: vec![true, !(9..15).contains(&k)],
                truth_distance: Some(1.0 - k as f64 * 0.01),
            })
            .collect()
    }

    #[test]
    fn histogram_counts_every_value_once() {
        let v: Vec<f64> = (0..100).map(|k| k as f64).collect();
        let (edges, counts) = histogram(&v);
        assert_eq!(counts.len(), 10);
        assert_eq!(edges.len(), 11);
        assert_eq!(counts.iter().sum::<usize>(), 100);
        assert!(counts.iter().all(|&c| c == 10), "{counts:?}");
        assert_eq!(histogram(&[]).1.iter().sum::<usize>(), 0);
    }

    #[test]
    fn charts_draw_what_they_are_given() {
        let f = frames();
        let svg = timeline_svg(&f, &["cam0", "cam1"], None).unwrap();
        assert!(svg.starts_with("<svg"));
        let red = "fill=\"#FF0000\"";
        // cam1's six unhealthy frame sets are red strips; cam0 has none.
        assert_eq!(svg.matches(red).count(), 6, "red strips");
        let [r, g, b] = action_color("stopped");
        let stopped = format!("fill=\"#{r:02X}{g:02X}{b:02X}\"");
        // Six bars and the key mark: the bars left of the key column, the mark in it.
        assert_eq!(svg.matches(&stopped).count(), 7);
        let edge = (RUN_PLOT_WIDTH - KEY_WIDTH) as f64;
        let (mut bars, mut marks) = (0, 0);
        for el in svg.split("<rect").skip(1).filter(|el| {
            el.split('>')
                .next()
                .is_some_and(|tag| tag.contains(&stopped))
        }) {
            if crate::plot::svg_x(el) >= edge {
                marks += 1;
            } else {
                bars += 1;
            }
        }
        assert_eq!((bars, marks), (6, 1));
        for s in ["kept", "stopped", "cam0", "cam1", "latency [ms]"] {
            assert!(svg.contains(s), "{s}");
        }
        assert!(!svg.contains(">replanned<"), "only actions that occur");
        // The baseline's strip: one rectangle per decision in its action's colour, its
        // actions in the key, the time axis long enough for its decisions.
        let waits: Vec<(f64, &str)> = (0..40)
            .map(|k| (k as f64 / 30.0, if k < 4 { "waiting" } else { "kept" }))
            .collect();
        let with = timeline_svg(&f, &["cam0", "cam1"], Some(&waits)).unwrap();
        let [r, g, b] = action_color("waiting");
        let waiting = format!("fill=\"#{r:02X}{g:02X}{b:02X}\"");
        assert_eq!(
            with.matches(&waiting).count(),
            4 + 1,
            "four strips and the key mark"
        );
        assert!(with.contains("knowing the obstacles") && with.contains("waiting"));
        assert!(
            !svg.contains("waiting"),
            "the key lists the baseline's actions only with it"
        );
        assert_eq!(with.matches(red).count(), 6, "camera strips unchanged");
        let hist = latency_histogram_svg(&f.iter().map(|f| f.latency_s).collect::<Vec<_>>());
        assert!(hist.unwrap().contains("frame sets"));
        let d = distance_svg(&f, Some(0.5)).unwrap();
        assert!(d.contains("distance [m]"));
        assert!(d.contains("stroke=\"#FF0000\""), "collision marker");
        assert!(
            !distance_svg(&f, None)
                .unwrap()
                .contains("stroke=\"#FF0000\"")
        );
    }
}
