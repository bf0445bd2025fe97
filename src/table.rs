//! TOML read into the typed tables of scene, study and mechanism files,
//! each error naming the key at fault (`regions[0].rho`) with its reason
//! (from text, also the line and the text there), the input a reason
//! echoes cut short. The files are read with a size limit, so that a path
//! to an endless file (`/dev/zero`) is refused instead of filling the memory.

use serde::de::DeserializeOwned;
use std::io::Read;
use std::path::Path;

/// The largest scene, study or mechanism file read: far beyond any a
/// person writes.
pub const MAX_INPUT_BYTES: u64 = 16 << 20;

/// The text of an input file of at most `MAX_INPUT_BYTES`.
pub fn read_input(path: &Path) -> std::io::Result<String> {
    let mut text = String::new();
    std::fs::File::open(path)?
        .take(MAX_INPUT_BYTES + 1)
        .read_to_string(&mut text)?;
    if text.len() as u64 > MAX_INPUT_BYTES {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "larger than the {} MiB an input file may be",
                MAX_INPUT_BYTES >> 20
            ),
        ));
    }
    Ok(text)
}

/// Why a table could not be read: the key at fault (empty for the text as
/// a whole) and the reason.
#[derive(Clone, Debug, PartialEq)]
pub struct TableError {
    /// The dotted key at fault, or empty when the text is not TOML at all.
    pub key: String,
    /// What is wrong there.
    pub reason: String,
}

/// The table of type `T` that `text` holds.
pub fn parse<T: DeserializeOwned>(text: &str) -> Result<T, TableError> {
    serde_path_to_error::deserialize(toml::Deserializer::new(text)).map_err(error)
}

/// The table of type `T` that a TOML value holds.
pub fn from_value<T: DeserializeOwned>(value: toml::Value) -> Result<T, TableError> {
    serde_path_to_error::deserialize(value).map_err(error)
}

/// The key and reason of a deserialization error.
fn error<E: std::fmt::Display>(error: serde_path_to_error::Error<E>) -> TableError {
    let key = match error.path().to_string().as_str() {
        "." => String::new(),
        path => path.to_string(),
    };
    TableError {
        key,
        reason: bounded(error.into_inner().to_string().trim_end()),
    }
}

/// The longest line of a message's echoed input, in characters.
const MAX_ECHO: usize = 200;

/// `text` with every line longer than `MAX_ECHO` characters cut there.
pub fn bounded(text: &str) -> String {
    text.lines()
        .map(|line| match line.char_indices().nth(MAX_ECHO) {
            Some((cut, _)) => format!("{}… (cut)", &line[..cut]),
            None => line.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n")
}
