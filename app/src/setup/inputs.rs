//! The set-up's own inputs: a slider that changes its value only when the user does, and a
//! combo box's name and choice for a screen reader.

/// A slider over `value` in `range`, shown with `decimals` decimals, with its label and
/// tooltip; returns whether the user changed the value. Leaving its number box without typing
/// (as tabbing through the controls does) writes back the value as shown, rounded: that is not
/// a change, and the value is kept as it was.
pub fn slider(
    ui: &mut egui::Ui,
    value: (&mut f64, std::ops::RangeInclusive<f64>, usize),
    text: impl Into<egui::WidgetText>,
    tip: &str,
) -> bool {
    slider_on(ui, value, (false, false), text, tip)
}

/// [`slider`] on a logarithmic scale, for a value that ranges over decades.
pub fn log_slider(
    ui: &mut egui::Ui,
    value: (&mut f64, std::ops::RangeInclusive<f64>, usize),
    text: impl Into<egui::WidgetText>,
    tip: &str,
) -> bool {
    slider_on(ui, value, (true, false), text, tip)
}

/// [`slider`], on a logarithmic scale if `log`, whose value changes only when the slider is
/// let go (or typed in, or moved by the keys): for an edit that means a new calibration.
pub fn released_slider(
    ui: &mut egui::Ui,
    value: (&mut f64, std::ops::RangeInclusive<f64>, usize),
    log: bool,
    text: impl Into<egui::WidgetText>,
    tip: &str,
) -> bool {
    slider_on(ui, value, (log, true), text, tip)
}

/// [`slider`], on a logarithmic scale if `log`, changing only when let go if `released`.
fn slider_on(
    ui: &mut egui::Ui,
    (value, range, decimals): (&mut f64, std::ops::RangeInclusive<f64>, usize),
    (log, released): (bool, bool),
    text: impl Into<egui::WidgetText>,
    tip: &str,
) -> bool {
    let old = *value;
    // The slider is given the value as shown: given more digits, it rounds them away itself
    // and reports a change on every frame (which a screen reader would read out each time).
    let mut shown = egui::emath::round_to_decimals(old, decimals);
    let response = ui
        .add(
            egui::Slider::new(&mut shown, range)
                .text(text)
                .fixed_decimals(decimals)
                .logarithmic(log)
                // A value from a link or a file outside the slider's range stays as it is
                // until the user moves the slider.
                .clamping(egui::SliderClamping::Edits),
        )
        .on_hover_text(tip);
    let changed = if released {
        response.drag_stopped() || (response.changed() && !response.dragged())
    } else {
        response.changed()
    };
    let half_digit = 0.5 * 10f64.powi(-(decimals as i32));
    if changed && (shown - old).abs() > half_digit * (1.0 + 1e-9) {
        *value = shown;
        true
    } else {
        false
    }
}

/// Tells a screen reader a choice's name and what is chosen (egui's combo box says only that
/// it is one).
pub fn say_choice(response: &egui::Response, name: &str, chosen: &str) {
    response.widget_info(|| {
        egui::WidgetInfo::labeled(
            egui::accesskit::Role::ComboBox,
            true,
            format!("{name}: {chosen}"),
        )
    });
}
