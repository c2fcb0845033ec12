//! What a file that is not a TOML scenario is told: binary content is named as such (an HDF5
//! result, an image) and never shown; a TOML syntax error gives its line, column and the
//! parser's short message, with an excerpt of that one line only when it is printable text,
//! cut to [`EXCERPT_CHARS`] characters around the column.

/// Most characters of the offending line shown under a syntax error.
pub const EXCERPT_CHARS: usize = 72;

/// Why the bytes of a scenario file are not TOML text: `Some` with a short description of
/// binary content (a NUL byte, or not UTF-8), naming HDF5 files and PNG images by their
/// signatures; `None` for text.
pub fn binary_content(bytes: &[u8]) -> Option<String> {
    let what = if bytes.starts_with(b"\x89HDF\r\n\x1a\n") {
        "an HDF5 file (a run's result file?)"
    } else if bytes.starts_with(b"\x89PNG\r\n\x1a\n") {
        "a PNG image"
    } else if bytes.starts_with(b"%PDF") {
        "a PDF document"
    } else if bytes.contains(&0) || std::str::from_utf8(bytes).is_err() {
        "binary content, not UTF-8 text"
    } else {
        return None;
    };
    Some(format!(
        "not a TOML scenario: {what}, {} bytes; a scenario is a TOML text file \
         (scenarios/*.toml)",
        bytes.len()
    ))
}

/// The message of a TOML syntax error in `text`: `TOML syntax error at line L, column C:
/// MESSAGE`, the line numbered below it with a caret at the column when that line is
/// printable text (cut to [`EXCERPT_CHARS`] characters around the column); `prefix` (e.g.
/// `"not a TOML scenario: "` for a file not named `.toml`) leads it.
pub fn syntax_error(text: &str, error: &toml::de::Error, prefix: &str) -> String {
    let message = error.message().trim();
    let Some(offset) = error.span().map(|s| s.start.min(text.len())) else {
        return format!("{prefix}TOML syntax error: {message}");
    };
    let line_start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[offset..].find('\n').map_or(text.len(), |i| offset + i);
    let line_no = text[..line_start].matches('\n').count() + 1;
    let line = text[line_start..line_end].trim_end_matches('\r');
    let column = text[line_start..offset].chars().count() + 1;
    let mut out = format!(
        "{prefix}TOML syntax error at line {line_no}, column {column}: {}",
        message.lines().next().unwrap_or("")
    );
    let printable = line.chars().all(|c| c == '\t' || !c.is_control());
    if printable && !line.trim().is_empty() {
        let chars: Vec<char> = line.chars().collect();
        let first = (column - 1).saturating_sub(EXCERPT_CHARS / 2);
        let first = first.min(chars.len().saturating_sub(EXCERPT_CHARS));
        let last = (first + EXCERPT_CHARS).min(chars.len());
        let head = if first > 0 { "..." } else { "" };
        let tail = if last < chars.len() { "..." } else { "" };
        let shown: String = chars[first..last].iter().collect();
        let gutter = format!("{line_no}");
        let caret = head.len() + (column - 1).saturating_sub(first);
        out += &format!(
            "\n  {gutter} | {head}{shown}{tail}\n  {} | {}^",
            " ".repeat(gutter.len()),
            " ".repeat(caret)
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn error_of(text: &str) -> toml::de::Error {
        text.parse::<toml::Table>().unwrap_err()
    }

    /// A syntax error of a scenario gives the line, the column, the parser's message and the
    /// one line with a caret under the column.
    #[test]
    fn a_syntax_error_shows_its_line_and_column_with_a_caret() {
        let text = "# a comment\n[rail]\nbeam = \"euler\nyoungs_modulus = 2\n";
        let m = syntax_error(text, &error_of(text), "");
        assert!(
            m.starts_with("TOML syntax error at line 3, column 14: "),
            "{m}"
        );
        assert!(
            m.contains("\n  3 | beam = \"euler\n    |              ^"),
            "{m}"
        );
        assert_eq!(m.lines().count(), 3, "{m}");
    }

    /// A long line (a JSON document, one line of 40 kB) is cut to the excerpt around the
    /// column: the message stays a few lines, whatever the file holds.
    #[test]
    fn a_long_line_is_cut_to_the_excerpt() {
        let text = format!("{{\"x\": [{}]}}", vec!["1.0e-3"; 5000].join(","));
        let m = syntax_error(&text, &error_of(&text), "not a TOML scenario: ");
        println!("{m}");
        assert!(m.starts_with("not a TOML scenario: TOML syntax error at line 1, column 1"));
        assert!(m.len() < 300, "{} characters: {m}", m.len());
        assert_eq!(m.lines().count(), 3, "{m}");
        assert!(m.contains("..."), "{m}");
    }

    /// Binary content is named, never shown: HDF5 and PNG by their signatures, any other
    /// file with a NUL byte or invalid UTF-8 as binary; text is `None`.
    #[test]
    fn binary_content_is_named_not_shown() {
        let hdf5 = b"\x89HDF\r\n\x1a\n\0\0\0\0\0\x08\x08\0";
        let png = b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR";
        for (bytes, what) in [
            (&hdf5[..], "an HDF5 file"),
            (&png[..], "a PNG image"),
            (&b"abc\0def"[..], "binary content"),
            (&b"caf\xe9"[..], "binary content"),
        ] {
            let m = binary_content(bytes).unwrap();
            assert!(m.starts_with("not a TOML scenario: "), "{m}");
            assert!(m.contains(what), "{m}");
            assert!(!m.contains("IHDR") && !m.contains("def"), "{m}");
        }
        assert_eq!(binary_content(b"[rail]\nbeam = \"timoshenko\"\n"), None);
    }
}
