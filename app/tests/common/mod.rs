//! What the tests that drive the whole lab share: the lab on an egui_kittest harness, started
//! as a host starts it.

use app::{LabApp, Startup, StatusSink};
use egui_kittest::Harness;

/// The lab on a harness.
pub type Lab = Harness<'static, Option<LabApp>>;

/// The lab on the harness's own context, as a host starts it, reporting its status to
/// `status` if given; the first frames have settled the layout.
pub fn lab(startup: Startup, status: Option<StatusSink>) -> Lab {
    let mut harness = Harness::builder()
        .with_size(egui::vec2(1400.0, 1600.0))
        // The harness draws a frame before the lab exists; the lab installs the same fonts.
        .with_context_setup(|ctx| ctx.set_fonts(app::fonts()))
        .build_ui_state(
            |ui, lab: &mut Option<LabApp>| {
                if let Some(lab) = lab {
                    lab.frame(ui);
                }
            },
            None,
        );
    let ctx = harness.ctx.clone();
    *harness.state_mut() = Some(LabApp::headless(&ctx, status, startup));
    // egui settles the layout (panel widths, window sizes) over the first frames; clicks go
    // where widgets are drawn, so let it settle first.
    harness.run_steps(4);
    harness
}
