//! Joint positions and velocities of a trajectory over time, as SVG (plotters' SVG backend
//! without font features: the labels are SVG text, rendered by whatever shows the file, so
//! no system fonts are needed to make it).

use argus_planner::Trajectory;
use plotters::prelude::*;

use crate::error::{Result, VizError};

/// Size of the SVG, pixels.
pub const PLOT_SIZE: (u32, u32) = (960, 640);

/// Width (pixels) of the key column right of each chart.
const KEY_WIDTH: u32 = 170;

fn plot_err(what: &str) -> impl Fn(String) -> VizError + '_ {
    move |message| VizError::Plot {
        what: what.into(),
        message,
    }
}

fn range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() {
        return -1.0..1.0;
    }
    let pad = ((hi - lo) * 0.05).max(1e-3);
    (lo - pad)..(hi + pad)
}

/// The SVG text of two stacked charts: positions (rad or m) and velocities over time, one line
/// per joint, labelled with `joint_names` in a key beside each chart (never over a curve).
pub fn trajectory_svg(traj: &Trajectory, joint_names: &[&str]) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, PLOT_SIZE).into_drawing_area();
        let e = plot_err("trajectory");
        root.fill(&WHITE).map_err(|x| e(x.to_string()))?;
        let (top, bottom) = root.split_vertically(PLOT_SIZE.1 / 2);
        let duration = traj.duration_s.max(1e-6);
        for (area, title, unit, data) in [
            (&top, "joint positions", "q [rad or m]", &traj.q),
            (&bottom, "joint velocities", "qd [rad/s or m/s]", &traj.qd),
        ] {
            // The key has its own column to the right: it never covers a curve.
            let (plot, key) = area.split_horizontally(PLOT_SIZE.0 - KEY_WIDTH);
            let yr = range(data.iter().flatten().copied());
            let mut chart = ChartBuilder::on(&plot)
                .caption(title, ("sans-serif", 18))
                .margin(12)
                .x_label_area_size(32)
                .y_label_area_size(56)
                .build_cartesian_2d(0.0..duration, yr)
                .map_err(|x| e(x.to_string()))?;
            chart
                .configure_mesh()
                .x_desc("t [s]")
                .y_desc(unit)
                .draw()
                .map_err(|x| e(x.to_string()))?;
            for j in 0..traj.dof() {
                let color = Palette99::pick(j).to_rgba();
                let name = joint_names
                    .get(j)
                    .map_or(format!("joint {j}"), |s| s.to_string());
                chart
                    .draw_series(LineSeries::new(
                        traj.t.iter().zip(data).map(|(t, q)| (*t, q[j])),
                        color.stroke_width(2),
                    ))
                    .map_err(|x| e(x.to_string()))?;
                let y = 44 + 20 * j as i32;
                key.draw(&PathElement::new(
                    vec![(4, y), (22, y)],
                    color.stroke_width(2),
                ))
                .map_err(|x| e(x.to_string()))?;
                key.draw(&Text::new(name, (28, y - 7), ("sans-serif", 13)))
                    .map_err(|x| e(x.to_string()))?;
            }
        }
        root.present().map_err(|x| e(x.to_string()))?;
    }
    Ok(svg)
}

/// The `x` attribute of the SVG element whose text follows its tag name (tests).
#[cfg(test)]
pub(crate) fn svg_x(el: &str) -> f64 {
    el.split("x=\"")
        .nth(1)
        .and_then(|r| r.split('"').next())
        .and_then(|v| v.parse().ok())
        .expect("an element with a numeric x")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_line_per_joint_and_chart() {
        let t: Vec<f64> = (0..11).map(|k| k as f64 * 0.1).collect();
        let traj = Trajectory {
            duration_s: 1.0,
            rate_hz: 10.0,
            q: t.iter().map(|t| vec![*t, -t]).collect(),
            qd: t.iter().map(|_| vec![1.0, -1.0]).collect(),
            t,
        };
        let svg = trajectory_svg(&traj, &["shoulder", "elbow"]).unwrap();
        assert!(svg.starts_with("<svg"), "{}", &svg[..80]);
        // Per joint: its line and its legend mark in each of the two charts.
        for j in 0..2 {
            let c = Palette99::pick(j).to_rgba();
            let stroke = format!("stroke=\"#{:02X}{:02X}{:02X}\"", c.0, c.1, c.2);
            assert_eq!(svg.matches(&stroke).count(), 4, "{stroke}");
        }
        for label in [
            "joint positions",
            "joint velocities",
            "shoulder",
            "elbow",
            "t [s]",
            "q [rad or m]",
            "qd [rad/s or m/s]",
        ] {
            assert!(svg.contains(label), "{label}");
        }
        // The curves stay left of the key column, the key's marks and names right of it.
        let edge = (PLOT_SIZE.0 - KEY_WIDTH) as f64;
        let xs = |points: &str| -> Vec<f64> {
            points
                .split_whitespace()
                .filter_map(|p| p.split(',').next()?.parse().ok())
                .collect()
        };
        let (mut curves, mut marks) = (0, 0);
        for el in svg.split("<polyline").skip(1) {
            if !el.contains("stroke-width=\"2\"") {
                continue;
            }
            let points = el
                .split("points=\"")
                .nth(1)
                .unwrap()
                .split('"')
                .next()
                .unwrap();
            let x = xs(points);
            if x.len() > 2 {
                curves += 1;
                assert!(x.iter().all(|&v| v < edge), "a curve enters the key");
            } else {
                marks += 1;
                assert!(x.iter().all(|&v| v >= edge), "a key mark over the chart");
            }
        }
        assert_eq!((curves, marks), (4, 4));
        for el in svg.split("<text").skip(1) {
            if el.contains("shoulder") || el.contains("elbow") {
                assert!(svg_x(el) >= edge, "a joint name over the chart");
            }
        }
    }
}
