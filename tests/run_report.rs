//! `argus run --report DIR`: the frame sets the library keeps for it, the files it writes, the
//! page opened in a real headless browser (Debian's `chromium`: every image decoded, no
//! console errors, a screenshot that is not blank), and a folder that cannot be written.
//!
//! Without chromium the browser test prints that it was skipped and passes, unless
//! `CI=true`, where it fails.

mod common;

use common::library;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use argus_scenarios::run::{KeepFrames, RunOptions};

/// The short run every test here uses: cam1 goes dark at 0.3 s.
const DURATION: &str = "1.5";

#[test]
fn the_run_keeps_the_first_the_changes_and_the_last_frame_set() {
    let loaded = argus_scenarios::load(&library("camera_fails")).unwrap();
    let run = |keep| {
        let opts = RunOptions {
            duration: Some(1.5),
            keep_frames: keep,
            ..RunOptions::default()
        };
        argus_scenarios::run::run(&loaded, &opts, &mut |_, _| {}).unwrap()
    };
    assert!(run(KeepFrames::None).kept.is_empty());
    let log = run(KeepFrames::Changes { max: 10 });
    let key = |k: usize| {
        let r = &log.events[k].report;
        (
            r.decision.action,
            r.health.iter().map(|h| h.is_ok()).collect::<Vec<_>>(),
        )
    };
    let last = log.events.len() - 1;
    let mut expected = vec![0];
    expected.extend((1..log.events.len()).filter(|&k| key(k) != key(k - 1)));
    if !expected.contains(&last) {
        expected.push(last);
    }
    let frames: Vec<usize> = log.kept.iter().map(|k| k.frame).collect();
    assert_eq!(frames, expected);
    assert!(frames.contains(&9), "cam1 goes dark at 0.3 s: {frames:?}");
    for kf in &log.kept {
        let e = &log.events[kf.frame];
        assert_eq!(kf.action, e.report.decision.action);
        assert_eq!(kf.t, e.report.decision.t);
        assert_eq!(kf.images.len(), 4);
        assert_eq!(kf.scene.cameras().len(), 4);
        assert_eq!(kf.scene.current(), e.report.q_capture);
        assert!(!kf.ahead.is_empty());
    }
    // cam1 is dark (a black frame, not a missing one) in the frame set where it failed.
    let dark = &log.kept.iter().find(|k| k.frame == 9).unwrap().images[1];
    assert!(dark.as_ref().unwrap().pixels().all(|p| p.0 == [0; 3]));
    // No changes allowed: the first and the last only.
    let log = run(KeepFrames::Changes { max: 0 });
    let frames: Vec<usize> = log.kept.iter().map(|k| k.frame).collect();
    assert_eq!(frames, [0, log.events.len() - 1]);
}

/// Writes the report of the short camera_fails run into `dir/report`.
fn write_report(dir: &Path) -> PathBuf {
    let report = dir.join("report");
    let scenario = library("camera_fails");
    let o = common::argus(
        &[
            "run",
            scenario.to_str().unwrap(),
            "--duration",
            DURATION,
            "--report",
            report.to_str().unwrap(),
        ],
        dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", common::stderr(&o));
    assert!(
        common::stdout(&o).contains(&format!("report: {}", report.join("index.html").display())),
        "{}",
        common::stdout(&o)
    );
    assert_eq!(common::stderr(&o), "", "piped: no progress bars");
    report
}

/// Every `src="..."` and `href="..."` of the page.
fn references(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    for attr in ["src=\"", "href=\""] {
        for (k, _) in html.match_indices(attr) {
            let rest = &html[k + attr.len()..];
            out.push(rest[..rest.find('"').unwrap()].to_string());
        }
    }
    out
}

#[test]
fn the_report_folder_holds_the_page_and_everything_it_shows() {
    let tmp = tempfile::tempdir().unwrap();
    let report = write_report(tmp.path());
    let html = std::fs::read_to_string(report.join("index.html")).unwrap();
    let refs = references(&html);
    let files: Vec<&String> = refs.iter().filter(|r| !r.starts_with('#')).collect();
    assert!(files.len() >= 5, "{refs:?}");
    for f in &files {
        assert!(
            !f.contains(':') && !f.contains('/'),
            "only files beside the page: {f}"
        );
        assert!(report.join(f).is_file(), "{f} is missing");
    }
    for name in [
        "timeline.svg",
        "latency.svg",
        "distance.svg",
        "frame_0000.png",
    ] {
        assert!(files.iter().any(|f| *f == name), "{name} is not shown");
    }
    // Links within the page point at snapshots that exist.
    for r in refs.iter().filter(|r| r.starts_with('#')) {
        assert!(html.contains(&format!("id=\"{}\"", &r[1..])), "{r}");
    }
    // The snapshot where cam1 went dark: a montage of the four 320 x 240 cameras.
    let img = image::open(report.join("frame_0009.png"))
        .unwrap()
        .to_rgb8();
    assert!(
        img.width() >= 2 * 320 && img.height() >= 2 * 240,
        "{:?}",
        img.dimensions()
    );
    assert!(
        html.contains("cam1: no contrast"),
        "the camera failure is listed"
    );
    for action in ["resumed", "kept", "stopped", "waiting"] {
        assert!(html.contains(&format!(">{action}</span>")), "{action}");
    }
    // Nothing else was left in the parent folder (no staging folders).
    let left: Vec<_> = std::fs::read_dir(tmp.path()).unwrap().collect();
    assert_eq!(left.len(), 1);
}

#[test]
fn a_report_folder_that_cannot_be_written_is_one_error_line_and_nothing_is_left() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("file");
    std::fs::write(&file, "").unwrap();
    let scenario = library("camera_fails");
    for target in [file.join("report"), file.clone()] {
        let o = common::argus(
            &[
                "run",
                scenario.to_str().unwrap(),
                "--duration",
                "0.2",
                "--report",
                target.to_str().unwrap(),
            ],
            tmp.path(),
        );
        let err = common::stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(target.to_str().unwrap()), "{err}");
        assert_eq!(common::stdout(&o), "", "the run did not start");
    }
    let left: Vec<_> = std::fs::read_dir(tmp.path()).unwrap().collect();
    assert_eq!(left.len(), 1, "only the file");
}

/// The browser, when installed.
fn chromium() -> Option<&'static str> {
    let ok = Command::new("chromium")
        .arg("--version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    ok.then_some("chromium")
}

/// Runs headless chromium on `page` with `args`, offline, in a fresh profile; kills it after
/// two minutes.
fn headless(page: &Path, args: &[&str]) -> Output {
    let profile = tempfile::tempdir().unwrap();
    let mut child = Command::new("chromium")
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--hide-scrollbars",
            "--host-resolver-rules=MAP * ~NOTFOUND",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .args(args)
        .arg(format!("file://{}", page.display()))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("chromium starts");
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(120) {
            let _ = child.kill();
            panic!("chromium did not finish within two minutes");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    child.wait_with_output().unwrap()
}

/// The attributes the page's self-check wrote on `<body>` (from `--dump-dom`).
fn body_tag(dom: &str) -> String {
    let k = dom.find("<body").expect("a body");
    dom[k..k + dom[k..].find('>').unwrap() + 1].to_string()
}

/// Console messages in chromium's log.
fn console_lines(log: &str) -> Vec<&str> {
    log.lines().filter(|l| l.contains(":CONSOLE")).collect()
}

#[test]
fn the_report_renders_in_a_headless_browser() {
    if chromium().is_none() {
        assert_ne!(
            std::env::var("CI").as_deref(),
            Ok("true"),
            "CI=true: chromium must be installed (apt-get install -y chromium)"
        );
        println!("skipped: chromium is not installed");
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let report = write_report(tmp.path());
    let page = report.join("index.html");
    let html = std::fs::read_to_string(&page).unwrap();
    let images = html.matches("<img ").count();

    let o = headless(&page, &["--virtual-time-budget=10000", "--dump-dom"]);
    let dom = String::from_utf8_lossy(&o.stdout);
    let log = String::from_utf8_lossy(&o.stderr);
    let body = body_tag(&dom);
    assert!(body.contains("data-ok=\"true\""), "{body}\n{log}");
    assert!(
        body.contains(&format!("data-images=\"{images}\"")),
        "{body}"
    );
    assert!(body.contains("data-errors=\"0\""), "{body}");
    assert!(console_lines(&log).is_empty(), "{log}");

    let shot = tmp.path().join("shot.png");
    let (w, h) = (1280u32, 2400u32);
    let o = headless(
        &page,
        &[
            &format!("--screenshot={}", shot.display()),
            &format!("--window-size={w},{h}"),
        ],
    );
    let img = image::open(&shot)
        .unwrap_or_else(|e| panic!("no screenshot: {e}\n{}", String::from_utf8_lossy(&o.stderr)))
        .to_rgb8();
    assert_eq!(img.dimensions(), (w, h));
    // Not blank: the dark montages and the coloured charts are on it.
    let dark = img.pixels().filter(|p| p.0.iter().all(|&c| c < 60)).count();
    let colors: std::collections::HashSet<[u8; 3]> = img.pixels().map(|p| p.0).collect();
    assert!(dark > (w * h) as usize / 50, "{dark} dark pixels");
    assert!(colors.len() > 200, "{} colours", colors.len());

    // The check can fail: a broken image and a script error are both reported.
    let broken = tmp.path().join("broken");
    std::fs::create_dir(&broken).unwrap();
    for entry in std::fs::read_dir(&report).unwrap() {
        let p = entry.unwrap().path();
        std::fs::copy(&p, broken.join(p.file_name().unwrap())).unwrap();
    }
    std::fs::write(broken.join("frame_0009.png"), b"not a png").unwrap();
    let bad = html.replace("</body>", "<script>no_such_function();</script></body>");
    std::fs::write(broken.join("index.html"), bad).unwrap();
    let o = headless(
        &broken.join("index.html"),
        &["--virtual-time-budget=10000", "--dump-dom"],
    );
    let body = body_tag(&String::from_utf8_lossy(&o.stdout));
    let log = String::from_utf8_lossy(&o.stderr);
    assert!(body.contains("data-ok=\"false\""), "{body}");
    assert!(body.contains("data-broken=\"frame_0009.png\""), "{body}");
    assert!(!body.contains("data-errors=\"0\""), "{body}");
    assert!(
        console_lines(&log)
            .iter()
            .any(|l| l.contains("no_such_function")),
        "{log}"
    );
}
