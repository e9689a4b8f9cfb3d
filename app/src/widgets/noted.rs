//! What widgets note about themselves in a frame (where they were drawn), kept in egui's
//! temporary memory under a name until the status hook takes it.

/// Notes `value` under `name` for this frame.
pub fn note<T: Clone + Send + Sync + 'static>(ctx: &egui::Context, name: &str, value: T) {
    ctx.data_mut(|d| d.insert_temp(egui::Id::unique(name), value));
}

/// Takes what was noted under `name`, if anything was, and forgets it.
pub fn take<T: Clone + Send + Sync + 'static>(ctx: &egui::Context, name: &str) -> Option<T> {
    let id = egui::Id::unique(name);
    ctx.data_mut(|d| {
        let noted = d.get_temp::<T>(id);
        d.remove::<T>(id);
        noted
    })
}

/// The name the arena's rectangle is noted under, each frame, before the windows are shown.
pub const ARENA: &str = "arena";

/// A notice over the top of the arena, in the middle of it and clear of the phone's bar and
/// the side panels, named `id`.
pub fn notice_area(ctx: &egui::Context, id: &str) -> egui::Area {
    egui::Area::new(egui::Id::unique(id))
        .pivot(egui::Align2::CENTER_TOP)
        .fixed_pos(window_area(ctx).center_top() + egui::vec2(0.0, 12.0))
        .constrain(true)
        .order(egui::Order::Foreground)
}

/// Where the windows open: over the arena, clear of the side panels (the controls, Learn),
/// or the whole content area before the arena was first drawn.
pub fn window_area(ctx: &egui::Context) -> egui::Rect {
    ctx.data(|d| d.get_temp::<egui::Rect>(egui::Id::unique(ARENA)))
        .unwrap_or_else(|| ctx.content_rect())
}
