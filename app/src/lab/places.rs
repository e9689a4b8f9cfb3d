//! Where the status hook says the lab's parts were drawn: points in CSS pixels, and whether a
//! window covers them.

/// Where things are, in the page's CSS pixels, so a test can press or look for them.
pub(super) struct Places<'a> {
    /// The lab's context.
    pub(super) ctx: &'a egui::Context,
    /// CSS pixels per egui point.
    pub(super) zoom: f32,
}

impl<'a> Places<'a> {
    /// Places in `ctx`.
    pub(super) fn new(ctx: &'a egui::Context) -> Self {
        Self {
            ctx,
            zoom: ctx.zoom_factor(),
        }
    }

    /// A point, as `x,y`.
    pub(super) fn point(&self, p: egui::Pos2) -> String {
        format!("{:.0},{:.0}", p.x * self.zoom, p.y * self.zoom)
    }

    /// A rectangle's centre, as `x,y`.
    pub(super) fn at(&self, r: egui::Rect) -> String {
        self.point(r.center())
    }

    /// Seen: not under a window (panels lie in the background layer).
    pub(super) fn clear(&self, p: egui::Pos2) -> bool {
        self.ctx
            .layer_id_at(p)
            .is_none_or(|l| l.order == egui::Order::Background)
    }
}
