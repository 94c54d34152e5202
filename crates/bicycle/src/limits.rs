//! The limits on sizes and ranges the analyses accept, so no input can make them allocate without
//! bound, run for ever or leave the range where the models mean something. Each is refused above
//! its limit with one sentence naming it (`crate::checks`). It imports nothing of the crate.

/// Most values in a sweep or a range (`--speeds`, `--vary`, `--frequencies`).
pub const MAX_POINTS: usize = 100_000;
/// Most output times of a simulation or a time response (`--outputs`).
pub const MAX_OUTPUTS: usize = 1_000_000;
/// Largest forward speed magnitude [m/s] (a hundred times a fast cyclist's; far beyond it the
/// knife-edge, no-slip model means nothing and its numbers overflow).
pub const MAX_SPEED: f64 = 1000.0;
/// Longest simulated or responded time [s].
pub const MAX_DURATION: f64 = 1e5;
/// Widest frequency range, in decades.
pub const MAX_DECADES: f64 = 30.0;
/// Largest parameter, measurement or configuration file [bytes].
pub const MAX_FILE_BYTES: u64 = 1 << 20;
/// Most parameter files in one chain of `base` references (a file starting from a file ...).
pub const MAX_BASE_DEPTH: usize = 16;
/// Most samples of a Monte Carlo run or a study (`--samples`): ten million, ten times the
/// million-sample study the speed goal names.
pub const MAX_SAMPLES: usize = 10_000_000;
/// Most characters of a user's text echoed in a message.
pub const MAX_ECHO: usize = 60;

/// `text` cut to [`MAX_ECHO`] characters (with an ellipsis), so a message never repeats unbounded
/// input.
pub fn clip(text: &str) -> String {
    if text.chars().count() <= MAX_ECHO {
        text.to_string()
    } else {
        let head: String = text.chars().take(MAX_ECHO).collect();
        format!("{head}...")
    }
}

/// Reads a whole text file of at most [`MAX_FILE_BYTES`] (a longer one, like `/dev/zero`, is not
/// one of ours).
pub fn read_file(path: &std::path::Path) -> std::io::Result<String> {
    use std::io::Read;
    let file = std::fs::File::open(path)?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("it is larger than {} KiB, which no parameter or body file is", MAX_FILE_BYTES / 1024),
        ));
    }
    String::from_utf8(bytes)
        .map_err(|_| std::io::Error::new(std::io::ErrorKind::InvalidData, "it is not UTF-8 text"))
}
