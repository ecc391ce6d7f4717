//! The map_server YAML subset: `key: value` lines, `#` comments, and the `[x, y, yaw]` origin.

use std::path::{Path, PathBuf};

use crate::error::{Error, ErrorKind};
use crate::geometry::Pose2;
use crate::occupancy::Thresholds;

/// How pixels map to occupancy, the `mode:` of a map_server YAML file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum MapMode {
    /// Occupied, free or unknown by the thresholds (pixels 0, 254, 205 when written).
    #[default]
    Trinary,
    /// As trinary at the ends, and linear in between: values 1..=99 survive.
    Scale,
    /// The pixel is the value: 0..=100, and 255 for unknown.
    Raw,
}

impl MapMode {
    /// The name used in the YAML file.
    pub fn as_str(self) -> &'static str {
        match self {
            MapMode::Trinary => "trinary",
            MapMode::Scale => "scale",
            MapMode::Raw => "raw",
        }
    }
}

/// The metadata of a map: everything the YAML file says.
#[derive(Clone, Debug, PartialEq)]
pub struct MapMetadata {
    /// The image file, as written in the YAML file (relative to the YAML file's directory).
    pub image: PathBuf,
    /// How pixels map to occupancy.
    pub mode: MapMode,
    /// Metres per cell.
    pub resolution: f64,
    /// The pose of the outer corner of the bottom-left pixel.
    pub origin: Pose2,
    /// Whether white means occupied.
    pub negate: bool,
    /// The thresholds pixels are read against.
    pub thresholds: Thresholds,
}

impl MapMetadata {
    /// The YAML text, in map_saver's layout. Numbers are written in Rust's shortest exact form,
    /// so that reading the file back gives the same `f64` values.
    pub fn to_yaml(&self) -> String {
        format!(
            "image: {}\nmode: {}\nresolution: {:?}\norigin: [{:?}, {:?}, {:?}]\nnegate: {}\noccupied_thresh: {:?}\nfree_thresh: {:?}\n",
            quote_if_needed(&self.image.display().to_string()),
            self.mode.as_str(),
            self.resolution,
            self.origin.x,
            self.origin.y,
            self.origin.yaw,
            u8::from(self.negate),
            self.thresholds.occupied(),
            self.thresholds.free(),
        )
    }
}

/// A string as a YAML scalar: quoted when a comment mark, a colon or a quote would change how it
/// reads back.
fn quote_if_needed(text: &str) -> String {
    let plain = !text.contains(['#', ':', '"', '\'']) && text.trim() == text;
    if plain {
        text.to_owned()
    } else if text.contains('"') {
        format!("'{text}'")
    } else {
        format!("\"{text}\"")
    }
}

/// A value and where it stood.
struct Entry<'a> {
    value: &'a str,
    line: usize,
    column: usize,
}

const KEYS: [&str; 7] = [
    "image",
    "mode",
    "resolution",
    "origin",
    "negate",
    "occupied_thresh",
    "free_thresh",
];

/// Parse the YAML of a map; `file` is named in errors.
///
/// Keys map_server does not read are ignored, as map_server ignores them. `mode` defaults to
/// trinary; the other six keys are required, as map_server requires them.
///
/// # Errors
/// [`ErrorKind::Yaml`] naming `file:line:column` and the field: a line that is not `key: value`,
/// a key given twice, a missing key, a value that does not parse or is out of range.
pub fn parse_metadata(text: &str, file: &Path) -> Result<MapMetadata, Error> {
    let mut entries: [Option<Entry<'_>>; 7] = Default::default();
    for (line_index, raw_line) in text.lines().enumerate() {
        let line = line_index + 1;
        let content = strip_comment(raw_line);
        if content.trim().is_empty() || content.trim() == "---" {
            continue;
        }
        let fail = |column: usize, field: Option<&str>, message: String| {
            yaml_error(file, line, column, field, message)
        };
        if content.starts_with([' ', '\t']) {
            return Err(fail(
                1,
                None,
                "nested values are not part of the map file format".into(),
            ));
        }
        let Some(colon) = content.find(':') else {
            return Err(fail(1, None, "expected `key: value`".into()));
        };
        let key = content[..colon].trim();
        let after = &content[colon + 1..];
        let value = after.trim();
        // Columns count characters, not bytes, from 1.
        let value_start = colon + 1 + (after.len() - after.trim_start().len());
        let column = content[..value_start].chars().count() + 1;
        let Some(slot) = KEYS.iter().position(|&k| k == key) else {
            continue;
        };
        if let Some(previous) = &entries[slot] {
            return Err(fail(
                1,
                Some(key),
                format!("given twice (first on line {})", previous.line),
            ));
        }
        if value.is_empty() {
            return Err(fail(column, Some(key), "has no value".into()));
        }
        entries[slot] = Some(Entry {
            value,
            line,
            column,
        });
    }

    let last_line = text.lines().count().max(1);
    let required = |slot: usize| {
        entries[slot]
            .as_ref()
            .ok_or_else(|| yaml_error(file, last_line, 1, Some(KEYS[slot]), "is missing".into()))
    };
    let image = unquote(required(0)?.value);
    let mode = match &entries[1] {
        None => MapMode::Trinary,
        Some(entry) => match unquote(entry.value) {
            "trinary" => MapMode::Trinary,
            "scale" => MapMode::Scale,
            "raw" => MapMode::Raw,
            other => {
                return Err(entry_error(
                    file,
                    entry,
                    "mode",
                    format!("`{other}` is not one of trinary, scale, raw"),
                ))
            }
        },
    };
    let resolution_entry = required(2)?;
    let resolution = number(file, resolution_entry, "resolution")?;
    if !(resolution.is_finite() && resolution > 0.0) {
        return Err(entry_error(
            file,
            resolution_entry,
            "resolution",
            "must be finite and > 0".into(),
        ));
    }
    let origin = origin(file, required(3)?)?;
    let negate_entry = required(4)?;
    let negate = match unquote(negate_entry.value) {
        "0" | "false" => false,
        "1" | "true" => true,
        other => {
            return Err(entry_error(
                file,
                negate_entry,
                "negate",
                format!("`{other}` is not 0, 1, true or false"),
            ))
        }
    };
    let occupied_entry = required(5)?;
    let occupied = number(file, occupied_entry, "occupied_thresh")?;
    let free_entry = required(6)?;
    let free = number(file, free_entry, "free_thresh")?;
    let thresholds = Thresholds::new(occupied, free).map_err(|e| {
        let (entry, field) = if (0.0..=1.0).contains(&occupied) {
            (free_entry, "free_thresh")
        } else {
            (occupied_entry, "occupied_thresh")
        };
        entry_error(file, entry, field, e.to_string())
    })?;
    if image.is_empty() {
        return Err(entry_error(file, required(0)?, "image", "is empty".into()));
    }
    Ok(MapMetadata {
        image: PathBuf::from(image),
        mode,
        resolution,
        origin,
        negate,
        thresholds,
    })
}

/// The line without a `#` comment (a `#` inside quotes is kept).
fn strip_comment(line: &str) -> &str {
    let mut quote = None;
    for (i, c) in line.char_indices() {
        match (quote, c) {
            (None, '"' | '\'') => quote = Some(c),
            (Some(q), c) if c == q => quote = None,
            (None, '#') => return &line[..i],
            _ => {}
        }
    }
    line
}

fn unquote(value: &str) -> &str {
    for q in ['"', '\''] {
        if value.len() >= 2 && value.starts_with(q) && value.ends_with(q) {
            return &value[1..value.len() - 1];
        }
    }
    value
}

fn number(file: &Path, entry: &Entry<'_>, field: &str) -> Result<f64, Error> {
    parse_number(unquote(entry.value)).ok_or_else(|| {
        entry_error(
            file,
            entry,
            field,
            format!("`{}` is not a number", entry.value),
        )
    })
}

fn parse_number(text: &str) -> Option<f64> {
    // YAML spells infinity and NaN `.inf` and `.nan`; Rust's `inf`/`nan` spellings are not YAML
    // numbers, and no field of a map file may be either.
    if text
        .chars()
        .any(|c| c.is_ascii_alphabetic() && !matches!(c, 'e' | 'E'))
    {
        return None;
    }
    text.parse().ok()
}

fn origin(file: &Path, entry: &Entry<'_>) -> Result<Pose2, Error> {
    let inner = entry
        .value
        .strip_prefix('[')
        .and_then(|v| v.strip_suffix(']'))
        .ok_or_else(|| entry_error(file, entry, "origin", "expected `[x, y, yaw]`".into()))?;
    let parts: Vec<&str> = inner.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(entry_error(
            file,
            entry,
            "origin",
            format!("expected three numbers [x, y, yaw], found {}", parts.len()),
        ));
    }
    let mut values = [0.0; 3];
    for (slot, (part, name)) in values.iter_mut().zip(parts.iter().zip(["x", "y", "yaw"])) {
        *slot = parse_number(part)
            .filter(|v| v.is_finite())
            .ok_or_else(|| {
                entry_error(
                    file,
                    entry,
                    "origin",
                    format!("{name} = `{part}` is not a finite number"),
                )
            })?;
    }
    Ok(Pose2::new(values[0], values[1], values[2]))
}

fn entry_error(file: &Path, entry: &Entry<'_>, field: &str, message: String) -> Error {
    yaml_error(file, entry.line, entry.column, Some(field), message)
}

fn yaml_error(
    file: &Path,
    line: usize,
    column: usize,
    field: Option<&str>,
    message: String,
) -> Error {
    Error::new(ErrorKind::Yaml {
        file: file.to_path_buf(),
        line,
        column,
        field: field.map(str::to_owned),
        message,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const SAVED: &str = "image: map.pgm\nmode: trinary\nresolution: 0.050\norigin: [-10.000, -10.000, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

    #[test]
    fn reads_what_map_saver_writes() {
        let m = parse_metadata(SAVED, Path::new("m.yaml")).unwrap();
        assert_eq!(m.image, PathBuf::from("map.pgm"));
        assert_eq!(m.resolution, 0.05);
        assert_eq!(m.origin, Pose2::new(-10.0, -10.0, 0.0));
        assert!(!m.negate);
        assert_eq!(m.thresholds, Thresholds::default());
        let again = parse_metadata(&m.to_yaml(), Path::new("m.yaml")).unwrap();
        assert_eq!(again, m);
    }

    #[test]
    fn errors_name_file_line_column_and_field() {
        let text = SAVED.replace("resolution: 0.050", "resolution: fine");
        let e = parse_metadata(&text, Path::new("m.yaml")).unwrap_err();
        assert_eq!(
            e.to_string(),
            "m.yaml:3:13: field `resolution`: `fine` is not a number"
        );
        let text = SAVED.replace("negate: 0\n", "");
        let e = parse_metadata(&text, Path::new("m.yaml")).unwrap_err();
        assert!(e.to_string().contains("field `negate`: is missing"), "{e}");
        let text = SAVED.replace("origin: [-10.000, -10.000, 0]", "origin: [1, 2]");
        let e = parse_metadata(&text, Path::new("m.yaml")).unwrap_err();
        assert!(
            e.to_string().starts_with("m.yaml:4:9: field `origin`"),
            "{e}"
        );
        let text = format!("{SAVED}mode: raw\n");
        let e = parse_metadata(&text, Path::new("m.yaml")).unwrap_err();
        assert!(
            e.to_string().contains("given twice (first on line 2)"),
            "{e}"
        );
        let text = SAVED.replace("free_thresh: 0.196", "free_thresh: 0.7");
        let e = parse_metadata(&text, Path::new("m.yaml")).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("m.yaml:7:14: field `free_thresh`"),
            "{e}"
        );
        let text = SAVED.replace("resolution: 0.050", "resolution: .inf");
        assert!(parse_metadata(&text, Path::new("m.yaml")).is_err());
    }

    #[test]
    fn columns_count_characters() {
        let text = SAVED.replace("image: map.pgm", "image: carte-é.pgm\nmodé: x");
        assert!(parse_metadata(&text, Path::new("m.yaml")).is_ok());
        let text = SAVED.replace("resolution: 0.050", "resolution:  «0.05»");
        let e = parse_metadata(&text, Path::new("m.yaml")).unwrap_err();
        assert!(
            e.to_string().starts_with("m.yaml:3:14: field `resolution`"),
            "{e}"
        );
    }

    #[test]
    fn comments_quotes_and_unknown_keys() {
        let text = format!(
            "# saved\n{}\nextra_key: 3 # ignored\n",
            SAVED.replace("image: map.pgm", "image: \"my #1.pgm\"  # the picture")
        );
        let m = parse_metadata(&text, Path::new("m.yaml")).unwrap();
        assert_eq!(m.image, PathBuf::from("my #1.pgm"));
    }
}
