//! The HTML page of a run report: one self-contained `index.html` (inline style and script,
//! no network resources) showing the images written beside it.
//!
//! The page checks itself when loaded: it counts its `<img>` elements, notes every one that
//! did not decode (`naturalWidth` 0) and every script or resource error, and writes the result
//! on `<body>` as `data-images`, `data-broken`, `data-errors` and `data-ok="true"` (all images
//! decoded, no error) — visible in the page's status line, and to a headless browser's
//! `--dump-dom`.

use std::fmt::Write;

use crate::run_plot::action_color;

/// One row of the frame table.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameRow {
    /// Frame index.
    pub frame: usize,
    /// Capture time, seconds.
    pub t: f64,
    /// The replanner's action.
    pub action: String,
    /// Scene update plus decision, seconds.
    pub latency_s: f64,
    /// Ground-truth smallest distance until the next frame set, metres.
    pub truth_distance: Option<f64>,
    /// Unhealthy cameras, each as `name: what is wrong`.
    pub cameras: Vec<String>,
    /// Anything else worth saying (e.g. that the stopping path was not free).
    pub note: String,
}

/// A picture in the report, written beside `index.html`.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// File name (relative to the report folder).
    pub file: String,
    /// Caption.
    pub caption: String,
    /// Frame index it shows, for the frame table's links (snapshots only).
    pub frame: Option<usize>,
}

/// Everything the page shows.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunReport {
    /// Page title (the scenario's name).
    pub title: String,
    /// The scenario's description.
    pub description: String,
    /// Summary as label–value pairs.
    pub summary: Vec<(String, String)>,
    /// The timeline chart.
    pub timeline: Option<Figure>,
    /// Snapshots of selected frame sets (montages of every camera).
    pub snapshots: Vec<Figure>,
    /// Further charts (latency histogram, ground-truth distance).
    pub charts: Vec<Figure>,
    /// One row per frame set.
    pub frames: Vec<FrameRow>,
}

/// `text` with `& < > " '` escaped for HTML.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

fn hex(c: [u8; 3]) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

const STYLE: &str = "body{font-family:sans-serif;margin:1.5em;color:#222;background:#fafafa}\
h1{margin-bottom:0.2em}table{border-collapse:collapse;font-size:0.9em}\
td,th{border:1px solid #ccc;padding:2px 8px;text-align:right}\
th{background:#eee}td.l{text-align:left}\
.tag{color:#fff;border-radius:3px;padding:0 6px}\
figure{margin:1em 0}figure img{max-width:100%;border:1px solid #bbb;background:#fff}\
.snaps{display:flex;flex-wrap:wrap;gap:1em}.snaps figure{margin:0;max-width:48%}\
#status{font-size:0.85em;color:#666}";

/// The self-check described in the module docs.
const SCRIPT: &str = r#"(function () {
  var errors = [];
  window.addEventListener('error', function (e) {
    errors.push(e.message || ('cannot load ' + (e.target && (e.target.src || e.target.href))));
  }, true);
  window.addEventListener('load', function () {
    var imgs = Array.prototype.slice.call(document.images);
    var broken = imgs.filter(function (i) { return !(i.complete && i.naturalWidth > 0); });
    var b = document.body;
    b.setAttribute('data-images', String(imgs.length));
    b.setAttribute('data-broken', broken.map(function (i) { return i.getAttribute('src'); }).join(' '));
    b.setAttribute('data-errors', String(errors.length));
    var ok = imgs.length > 0 && broken.length === 0 && errors.length === 0;
    b.setAttribute('data-ok', ok ? 'true' : 'false');
    document.getElementById('status').textContent = ok
      ? 'page check: all ' + imgs.length + ' images shown'
      : 'page check FAILED: ' + broken.length + ' of ' + imgs.length + ' images broken, ' + errors.length + ' errors';
  });
})();"#;

fn figure(out: &mut String, f: &Figure) {
    let id = f
        .frame
        .map(|k| format!(" id=\"frame-{k}\""))
        .unwrap_or_default();
    let _ = writeln!(
        out,
        "<figure{id}><img src=\"{}\" alt=\"{}\"><figcaption>{}</figcaption></figure>",
        escape(&f.file),
        escape(&f.caption),
        escape(&f.caption)
    );
}

fn tag(action: &str) -> String {
    format!(
        "<span class=\"tag\" style=\"background:{}\">{}</span>",
        hex(action_color(action)),
        escape(action)
    )
}

fn row(out: &mut String, r: &FrameRow, snap: bool) {
    let frame = if snap {
        format!("<a href=\"#frame-{0}\">{0}</a>", r.frame)
    } else {
        r.frame.to_string()
    };
    let _ = writeln!(
        out,
        "<tr><td>{frame}</td><td>{:.3}</td><td class=\"l\">{}</td><td>{:.1}</td><td>{}</td><td class=\"l\">{}</td><td class=\"l\">{}</td></tr>",
        r.t,
        tag(&r.action),
        r.latency_s * 1e3,
        r.truth_distance.map_or("-".into(), |d| format!("{d:.3}")),
        escape(&r.cameras.join("; ")),
        escape(&r.note),
    );
}

fn table(out: &mut String, rows: &[&FrameRow], snaps: &[usize]) {
    out.push_str("<table><tr><th>frame</th><th>t [s]</th><th>action</th><th>latency [ms]</th><th>truth distance [m]</th><th>camera failures</th><th>note</th></tr>\n");
    for r in rows {
        row(out, r, snaps.contains(&r.frame));
    }
    out.push_str("</table>\n");
}

/// Whether row `k` is an event: the first, the last, or a change of action or camera health
/// from the row before (a re-plan is always one).
fn is_event(rows: &[FrameRow], k: usize) -> bool {
    k == 0
        || k + 1 == rows.len()
        || rows[k].action == "replanned"
        || rows[k].action != rows[k - 1].action
        || rows[k].cameras != rows[k - 1].cameras
}

/// The page's HTML.
pub fn html(r: &RunReport) -> String {
    let mut out = String::new();
    let title = escape(&r.title);
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>argus run: {title}</title>\n<style>{STYLE}</style>\n<script>{SCRIPT}</script>\n</head><body>\n<h1>argus run: {title}</h1>\n<p>{}</p>\n<p id=\"status\">page check: not run (scripts off?)</p>\n",
        escape(&r.description)
    );
    out.push_str("<h2>Summary</h2>\n<table>\n");
    for (k, v) in &r.summary {
        let _ = writeln!(
            out,
            "<tr><th class=\"l\">{}</th><td class=\"l\">{}</td></tr>",
            escape(k),
            escape(v)
        );
    }
    out.push_str("</table>\n<h2>Timeline</h2>\n");
    if let Some(f) = &r.timeline {
        figure(&mut out, f);
    }
    let snaps: Vec<usize> = r.snapshots.iter().filter_map(|f| f.frame).collect();
    let events: Vec<&FrameRow> = (0..r.frames.len())
        .filter(|&k| is_event(&r.frames, k))
        .map(|k| &r.frames[k])
        .collect();
    let _ = writeln!(
        out,
        "<h3>Events ({} of {} frame sets)</h3>",
        events.len(),
        r.frames.len()
    );
    table(&mut out, &events, &snaps);
    out.push_str("<h2>Selected frame sets</h2>\n<p>Every camera: the frame dimmed, obstacle pixels blue, pseudo-obstacle pixels orange, unseen pixels purple, the robot outlined white, the commanded path ahead from green to yellow, intersections red.</p>\n<div class=\"snaps\">\n");
    for f in &r.snapshots {
        figure(&mut out, f);
    }
    out.push_str("</div>\n<h2>Charts</h2>\n");
    for f in &r.charts {
        figure(&mut out, f);
    }
    let all: Vec<&FrameRow> = r.frames.iter().collect();
    let _ = writeln!(
        out,
        "<details><summary>All {} frame sets</summary>",
        all.len()
    );
    table(&mut out, &all, &snaps);
    out.push_str("</details>\n</body></html>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(k: usize, action: &str, cameras: &[&str]) -> FrameRow {
        FrameRow {
            frame: k,
            t: k as f64 * 0.1,
            action: action.into(),
            latency_s: 0.004,
            truth_distance: None,
            cameras: cameras.iter().map(|s| s.to_string()).collect(),
            note: String::new(),
        }
    }

    #[test]
    fn events_snapshots_and_escaping() {
        let frames = vec![
            frame(0, "resumed", &[]),
            frame(1, "kept", &[]),
            frame(2, "kept", &[]),
            frame(3, "kept", &["cam1: dark <0>"]),
            frame(4, "stopped", &["cam1: dark <0>"]),
            frame(5, "stopped", &["cam1: dark <0>"]),
            frame(6, "stopped", &["cam1: dark <0>"]),
        ];
        let events: Vec<usize> = (0..frames.len())
            .filter(|&k| is_event(&frames, k))
            .collect();
        assert_eq!(events, [0, 1, 3, 4, 6]);
        let r = RunReport {
            title: "a<b".into(),
            frames,
            snapshots: vec![Figure {
                file: "frame_0004.png".into(),
                caption: "frame 4".into(),
                frame: Some(4),
            }],
            ..RunReport::default()
        };
        let h = html(&r);
        assert!(h.contains("argus run: a&lt;b"));
        assert!(h.contains("dark &lt;0&gt;"));
        assert!(h.contains("<img src=\"frame_0004.png\""));
        assert!(h.contains("id=\"frame-4\""));
        // The frame is linked in the events table and in the full table.
        assert_eq!(h.matches("href=\"#frame-4\"").count(), 2);
        assert!(h.contains("Events (5 of 7 frame sets)"));
        assert!(!h.contains("http"), "no network resources");
    }
}
