//! Small pieces every window uses: charts, colours, the progress bar, and what widgets note
//! about where they were drawn.

pub mod chart;
pub mod colours;
pub mod noted;
pub mod progress;
