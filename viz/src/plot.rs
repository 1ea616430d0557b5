//! Joint positions and velocities of a trajectory over time, as SVG (plotters' SVG backend
//! without font features: the labels are SVG text, rendered by whatever shows the file, so
//! no system fonts are needed to make it).

use argus_planner::Trajectory;
use plotters::prelude::*;

use crate::error::{Result, VizError};

/// Size of the SVG, pixels.
pub const PLOT_SIZE: (u32, u32) = (960, 640);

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
/// per joint, labelled with `joint_names`.
pub fn trajectory_svg(traj: &Trajectory, joint_names: &[&str]) -> Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, PLOT_SIZE).into_drawing_area();
        let e = plot_err("trajectory");
        root.fill(&WHITE).map_err(|x| e(x.to_string()))?;
        let (top, bottom) = root.split_vertically(PLOT_SIZE.1 / 2);
        let duration = traj.duration_s.max(1e-6);
        for (area, title, unit, data) in [
            (&top, "joint positions", "q", &traj.q),
            (&bottom, "joint velocities", "qd", &traj.qd),
        ] {
            let yr = range(data.iter().flatten().copied());
            let mut chart = ChartBuilder::on(area)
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
                    .map_err(|x| e(x.to_string()))?
                    .label(name)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                    });
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()
                .map_err(|x| e(x.to_string()))?;
        }
        root.present().map_err(|x| e(x.to_string()))?;
    }
    Ok(svg)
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
        ] {
            assert!(svg.contains(label), "{label}");
        }
    }
}
