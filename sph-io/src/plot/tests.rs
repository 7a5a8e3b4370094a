use super::*;

fn dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("sph-io-plot-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn two_series() -> Panel {
    Panel::new("time t", "energy E")
        .title("decay")
        .series(Series::line([(0.0, 1.0), (1.0, 0.5), (2.0, 0.25)]).label("computed"))
        .series(
            Series::markers([(0.0, 1.0), (2.0, 0.3)])
                .label("reference")
                .colour(Colour::RED),
        )
}

/// The texts of the SVG, in order, trimmed.
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| t.split_once('>'))
        .filter_map(|(_, t)| t.split_once("</text>"))
        .map(|(t, _)| t.trim().to_string())
        .collect()
}

/// The numbers among the texts (the tick labels).
fn tick_values(svg: &str) -> Vec<f64> {
    texts(svg).iter().filter_map(|t| t.parse().ok()).collect()
}

#[test]
fn writes_the_file_with_its_labels_and_legend() {
    let d = dir("write");
    let path = d.join("sub").join("fig.svg");
    Figure::new(640, 480)
        .title("whole figure")
        .panel(two_series())
        .write_svg(&path)
        .unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(svg.starts_with("<svg"), "{svg}");
    for text in ["time t", "energy E", "decay", "whole figure", "computed", "reference"] {
        assert!(svg.contains(text), "{text} missing");
    }
    // The line and the red markers were drawn.
    assert!(svg.contains("<polyline"), "no line");
    assert!(svg.contains("#FF0000"), "no red markers");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn unlabelled_series_make_no_legend() {
    let svg = Figure::new(400, 300)
        .panel(Panel::new("x", "y").series(Series::line([(0.0, 0.0), (1.0, 1.0)])))
        .to_svg()
        .unwrap();
    // The legend box is the only rectangle with a black border over a white fill.
    let labelled = Figure::new(400, 300)
        .panel(Panel::new("x", "y").series(Series::line([(0.0, 0.0), (1.0, 1.0)]).label("l")))
        .to_svg()
        .unwrap();
    assert!(labelled.matches("<rect").count() > svg.matches("<rect").count());
    assert!(texts(&labelled).contains(&"l".to_string()) && !texts(&svg).contains(&"l".to_string()));
}

#[test]
fn non_finite_points_are_skipped() {
    let clean = Figure::new(400, 300)
        .panel(Panel::new("x", "y").series(Series::line([(0.0, 0.0), (2.0, 4.0)])))
        .to_svg()
        .unwrap();
    let dirty = Figure::new(400, 300)
        .panel(Panel::new("x", "y").series(Series::line([
            (0.0, 0.0),
            (1.0, f64::NAN),
            (f64::INFINITY, 1.0),
            (1.5, f64::NEG_INFINITY),
            (2.0, 4.0),
        ])))
        .to_svg()
        .unwrap();
    // Same fitted ranges, same line: the bad points left no trace.
    assert_eq!(clean, dirty);
    assert!(!dirty.contains("NaN") && !dirty.contains("inf"));
}

#[test]
fn empty_series_draw_nothing_and_have_no_legend_entry() {
    let svg = Figure::new(400, 300)
        .panel(
            Panel::new("x", "y")
                .series(Series::markers(Vec::new()).label("nothing here"))
                .series(Series::line([(f64::NAN, 1.0)]).label("nor here"))
                .series(Series::line([(0.0, 1.0), (1.0, 2.0)]).label("drawn")),
        )
        .to_svg()
        .unwrap();
    assert!(!svg.contains("nothing here") && !svg.contains("nor here"));
    assert!(svg.contains("drawn"));
    // A panel with no data at all still draws, on unit ranges.
    let empty = Figure::new(400, 300).panel(Panel::new("x", "y")).to_svg().unwrap();
    assert!(texts(&empty).contains(&"x".to_string()), "{empty}");
}

#[test]
fn fitted_ranges_pad_the_data_and_given_ranges_are_kept() {
    // Data from 10 to 20 in y: padded by 5 % of the span, so ticks stay within [9.5, 20.5].
    let fitted = Figure::new(400, 300)
        .panel(Panel::new("x", "y").series(Series::line([(0.0, 10.0), (1.0, 20.0)])))
        .to_svg()
        .unwrap();
    let ticks = tick_values(&fitted);
    assert!(
        ticks.iter().any(|&v| v >= 10.0) && ticks.iter().all(|&v| v <= 20.5),
        "{ticks:?}"
    );
    let given = Figure::new(400, 300)
        .panel(
            Panel::new("x", "y")
                .y_range(-100.0, 100.0)
                .series(Series::line([(0.0, 10.0), (1.0, 20.0)])),
        )
        .to_svg()
        .unwrap();
    assert!(tick_values(&given).iter().any(|&v| v <= -50.0), "given range not used");
}

#[test]
fn log_axes_skip_non_positive_values() {
    let svg = Figure::new(500, 400)
        .panel(
            Panel::new("wall time (s)", "error")
                .x_log()
                .y_log()
                .series(Series::line([(0.1, 1e-1), (1.0, 0.0), (10.0, -1.0), (100.0, 1e-3)]).label("model")),
        )
        .to_svg()
        .unwrap();
    assert!(svg.contains("model") && svg.contains("wall time (s)"));
    let bad = Figure::new(500, 400)
        .panel(Panel::new("t", "e").x_log().x_range(0.0, 10.0))
        .to_svg();
    let msg = bad.unwrap_err().to_string();
    assert!(msg.contains("positive") && msg.contains("\"t\""), "{msg}");
}

#[test]
fn layouts_draw_every_panel_and_markers_of_every_shape() {
    for layout in [Layout::Stacked, Layout::SideBySide, Layout::Grid { columns: 2 }] {
        let mut fig = Figure::new(800, 600).layout(layout);
        for (k, shape) in [Marker::Circle, Marker::Triangle, Marker::Square, Marker::Cross]
            .into_iter()
            .enumerate()
        {
            fig = fig.panel(
                Panel::new(format!("x{k}"), "y")
                    .legend(Legend::LowerLeft)
                    .x_band(0.2, 0.4, Colour(220, 230, 255))
                    .series(
                        Series::markers([(0.0, 0.0), (1.0, 1.0)])
                            .shape(shape)
                            .size(5)
                            .label(format!("s{k}")),
                    ),
            );
        }
        let svg = fig.to_svg().unwrap();
        for k in 0..4 {
            assert!(
                svg.contains(&format!("x{k}")) && svg.contains(&format!("s{k}")),
                "{layout:?}: panel {k}"
            );
        }
        assert!(svg.contains("#DCE6FF"), "{layout:?}: band not drawn");
    }
}

#[test]
fn bad_input_is_refused_with_a_clear_message() {
    let none = Figure::new(400, 300).to_svg().unwrap_err();
    assert_eq!(none.kind(), io::ErrorKind::InvalidInput);
    assert!(none.to_string().contains("at least one panel"));
    let backwards = Figure::new(400, 300)
        .panel(Panel::new("x", "y"))
        .panel(Panel::new("u", "v").title("second").y_range(1.0, 0.0))
        .to_svg()
        .unwrap_err();
    let msg = backwards.to_string();
    assert!(
        msg.contains("panel 2") && msg.contains("second") && msg.contains("\"v\""),
        "{msg}"
    );
}

#[test]
fn an_unwritable_path_is_named_in_the_error() {
    let d = dir("badpath");
    std::fs::create_dir_all(&d).unwrap();
    // A regular file where the figure's directory should be.
    let blocker = d.join("not-a-dir");
    std::fs::write(&blocker, b"x").unwrap();
    let path = blocker.join("fig.svg");
    let err = Figure::new(400, 300).panel(two_series()).write_svg(&path).unwrap_err();
    assert!(err.to_string().contains(&path.display().to_string()), "{err}");
    std::fs::remove_dir_all(&d).unwrap();
}
