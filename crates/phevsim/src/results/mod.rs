//! Run results: history columns recorded during a run, typed records, the
//! metrics summary, and writing them whole (atomically) into an output
//! directory.

mod history;
mod output;
mod record;

pub use history::History;
pub use output::{prepare_output_dir, write_atomic, write_json, Metrics, StagedOutput};
pub use record::{Record, Recorder, MAX_ROWS};
