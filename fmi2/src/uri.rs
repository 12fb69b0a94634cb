//! `fmuResourceLocation` as a path and back: FMI 2.0 passes the unpacked `resources/`
//! directory as a file URI (RFC 8089), with percent-escapes for bytes outside the URI
//! alphabet. On Unix-likes: `file:///abs/path`, `file://localhost/abs/path`, `file:/abs/path`.
//! On Windows also drive letters (`file:///C:/dir`, `file:/C:/dir`, `file:///C|/dir`) and UNC
//! shares (`file://server/share/dir`, `file:////server/share/dir`).
//!
//! The parsing works for either [`PathStyle`] on any platform, so both are tested everywhere;
//! [`file_uri_to_path`] and [`path_to_file_uri`] use the platform's own.

use std::path::{Path, PathBuf};

/// Why a resource location is not a usable local file URI.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum UriError {
    /// Another scheme than `file:`.
    #[error("\"{0}\" is not a file: URI")]
    NotFile(String),
    /// A host other than empty or `localhost` (allowed on Windows as a UNC share).
    #[error("\"{0}\" names a remote host; only local file URIs are supported")]
    RemoteHost(String),
    /// The path part is not absolute.
    #[error("\"{0}\" does not hold an absolute path")]
    NotAbsolute(String),
    /// A `%` not followed by two hex digits.
    #[error("\"{0}\" has a malformed percent-escape")]
    BadEscape(String),
    /// A Windows path whose escapes decode to bytes that are not UTF-8.
    #[error("\"{0}\" does not decode to UTF-8, which a Windows path needs")]
    NotUtf8(String),
}

/// How a platform spells absolute paths.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PathStyle {
    /// `/abs/path`, any bytes but NUL.
    Unix,
    /// `C:\dir` or `\\server\share\dir`, Unicode.
    Windows,
}

impl PathStyle {
    /// This platform's.
    pub const NATIVE: PathStyle = if cfg!(windows) {
        PathStyle::Windows
    } else {
        PathStyle::Unix
    };
}

/// Converts a file URI into a local path of this platform, decoding percent-escapes.
pub fn file_uri_to_path(uri: &str) -> Result<PathBuf, UriError> {
    let bytes = decode(uri, PathStyle::NATIVE)?;
    bytes_to_path(bytes, uri)
}

/// The file URI of the absolute local `path` of this platform, escaping every byte but the
/// unreserved characters and `/` (and the drive letter's `:` on Windows).
pub fn path_to_file_uri(path: &Path) -> String {
    encode(&path_bytes(path), PathStyle::NATIVE)
}

#[cfg(unix)]
fn bytes_to_path(bytes: Vec<u8>, _uri: &str) -> Result<PathBuf, UriError> {
    use std::os::unix::ffi::OsStringExt;
    Ok(PathBuf::from(std::ffi::OsString::from_vec(bytes)))
}

#[cfg(not(unix))]
fn bytes_to_path(bytes: Vec<u8>, uri: &str) -> Result<PathBuf, UriError> {
    String::from_utf8(bytes)
        .map(PathBuf::from)
        .map_err(|_| UriError::NotUtf8(uri.to_owned()))
}

#[cfg(unix)]
fn path_bytes(path: &Path) -> Vec<u8> {
    use std::os::unix::ffi::OsStrExt;
    path.as_os_str().as_bytes().to_vec()
}

#[cfg(not(unix))]
fn path_bytes(path: &Path) -> Vec<u8> {
    path.to_string_lossy().into_owned().into_bytes()
}

/// The path bytes a file URI names, spelled in `style`.
pub fn decode(uri: &str, style: PathStyle) -> Result<Vec<u8>, UriError> {
    let Some(rest) = strip_prefix_ignore_case(uri, "file:") else {
        return Err(UriError::NotFile(uri.to_owned()));
    };
    let (host, path) = match rest.strip_prefix("//") {
        // `file:////server/share`: a UNC path in the path part.
        Some(unc) if unc.starts_with("//") => ("", unc),
        Some(authority_and_path) => {
            let slash = authority_and_path
                .find('/')
                .unwrap_or(authority_and_path.len());
            authority_and_path.split_at(slash)
        }
        None => ("", rest),
    };
    let host = if host.eq_ignore_ascii_case("localhost") {
        ""
    } else {
        host
    };
    // FMI hosts escape '?' and '#'; a literal one belongs to the path, not to a query.
    let decoded = percent_decode(path).ok_or_else(|| UriError::BadEscape(uri.to_owned()))?;
    match style {
        PathStyle::Unix => {
            if !host.is_empty() {
                return Err(UriError::RemoteHost(uri.to_owned()));
            }
            if !decoded.starts_with(b"/") {
                return Err(UriError::NotAbsolute(uri.to_owned()));
            }
            Ok(decoded)
        }
        PathStyle::Windows => windows_path(host, &decoded)
            .map(|p| p.replace('/', "\\").into_bytes())
            .ok_or_else(|| UriError::NotAbsolute(uri.to_owned())),
    }
}

/// The Windows path of a URI's decoded `host` and `path`, still with `/` separators:
/// `C:/dir` for a drive letter (`/C:/dir`, `C:/dir`, `/C|/dir`), `//server/share/dir` for a
/// host or a path that starts with two slashes; `None` for anything else, which Windows
/// would not take as absolute.
fn windows_path(host: &str, path: &[u8]) -> Option<String> {
    let path = std::str::from_utf8(path).ok()?;
    if !host.is_empty() {
        return Some(format!("//{host}{path}"));
    }
    if path.starts_with("//") {
        return Some(path.to_owned());
    }
    let drive = path.strip_prefix('/').unwrap_or(path);
    let bytes = drive.as_bytes();
    let has_drive = bytes.len() >= 2
        && bytes[0].is_ascii_alphabetic()
        && matches!(bytes[1], b':' | b'|')
        && (bytes.len() == 2 || bytes[2] == b'/');
    has_drive.then(|| format!("{}:{}", &drive[..1], &drive[2..]))
}

/// The file URI of `path`, an absolute path spelled in `style`.
pub fn encode(path: &[u8], style: PathStyle) -> String {
    let mut uri = String::from("file://");
    let escape = |uri: &mut String, bytes: &[u8]| {
        for &byte in bytes {
            if byte.is_ascii_alphanumeric() || b"-._~/".contains(&byte) {
                uri.push(byte as char);
            } else {
                uri.push_str(&format!("%{byte:02X}"));
            }
        }
    };
    match style {
        PathStyle::Unix => escape(&mut uri, path),
        PathStyle::Windows => {
            let text = String::from_utf8_lossy(path).replace('\\', "/");
            // Verbatim prefixes, as `std::fs::canonicalize` gives them.
            let text = if let Some(unc) = text.strip_prefix("//?/UNC/") {
                format!("//{unc}")
            } else {
                text.strip_prefix("//?/").unwrap_or(&text).to_owned()
            };
            if let Some(unc) = text.strip_prefix("//") {
                // `//server/share/dir`: the server is the URI's host.
                let slash = unc.find('/').unwrap_or(unc.len());
                escape(&mut uri, &unc.as_bytes()[..slash]);
                escape(&mut uri, &unc.as_bytes()[slash..]);
            } else {
                let bytes = text.as_bytes();
                if bytes.len() >= 2 && bytes[0].is_ascii_alphabetic() && bytes[1] == b':' {
                    uri.push('/');
                    uri.push(bytes[0] as char);
                    uri.push(':');
                    escape(&mut uri, &bytes[2..]);
                } else {
                    escape(&mut uri, bytes);
                }
            }
        }
    }
    uri
}

fn strip_prefix_ignore_case<'a>(text: &'a str, prefix: &str) -> Option<&'a str> {
    let head = text.get(..prefix.len())?;
    head.eq_ignore_ascii_case(prefix)
        .then(|| &text[prefix.len()..])
}

fn percent_decode(text: &str) -> Option<Vec<u8>> {
    let bytes = text.as_bytes();
    let mut decoded = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = text.get(i + 1..i + 3)?;
            if !hex.bytes().all(|b| b.is_ascii_hexdigit()) {
                return None;
            }
            decoded.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            decoded.push(bytes[i]);
            i += 1;
        }
    }
    Some(decoded)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unix(uri: &str) -> Result<String, UriError> {
        decode(uri, PathStyle::Unix).map(|b| String::from_utf8(b).unwrap())
    }

    fn windows(uri: &str) -> Result<String, UriError> {
        decode(uri, PathStyle::Windows).map(|b| String::from_utf8(b).unwrap())
    }

    #[test]
    fn accepts_the_three_spellings() {
        for uri in [
            "file:///tmp/fmu/resources",
            "file://localhost/tmp/fmu/resources",
            "file:/tmp/fmu/resources",
            "FILE:///tmp/fmu/resources",
        ] {
            assert_eq!(unix(uri), Ok("/tmp/fmu/resources".into()), "{uri}");
        }
    }

    #[test]
    fn decodes_percent_escapes() {
        assert_eq!(
            unix("file:///tmp/my%20fmu/r%C3%A9sources/"),
            Ok("/tmp/my fmu/résources/".into())
        );
        assert_eq!(
            windows("file:///C:/my%20fmu/r%C3%A9sources/"),
            Ok("C:\\my fmu\\résources\\".into())
        );
    }

    #[test]
    fn rejects_what_is_not_a_local_absolute_file_uri() {
        assert!(matches!(unix("http://x/y"), Err(UriError::NotFile(_))));
        assert!(matches!(unix("/tmp/x"), Err(UriError::NotFile(_))));
        assert!(matches!(
            unix("file://server/share"),
            Err(UriError::RemoteHost(_))
        ));
        assert!(matches!(
            unix("file:relative/x"),
            Err(UriError::NotAbsolute(_))
        ));
        assert!(matches!(
            unix("file:///tmp/%zz"),
            Err(UriError::BadEscape(_))
        ));
        assert!(matches!(
            unix("file:///tmp/%4"),
            Err(UriError::BadEscape(_))
        ));
        assert!(matches!(
            unix("file:///tmp/%+1"),
            Err(UriError::BadEscape(_))
        ));
        assert_eq!(unix("file:///tmp/a#b?c"), Ok("/tmp/a#b?c".into()));
    }

    #[test]
    fn windows_drive_letters_in_every_spelling() {
        for uri in [
            "file:///C:/Users/me/fmu/resources",
            "file://localhost/C:/Users/me/fmu/resources",
            "file:/C:/Users/me/fmu/resources",
            "file:C:/Users/me/fmu/resources",
            "file:///C|/Users/me/fmu/resources",
            "file:///C%3A/Users/me/fmu/resources",
        ] {
            assert_eq!(
                windows(uri),
                Ok("C:\\Users\\me\\fmu\\resources".into()),
                "{uri}"
            );
        }
        assert_eq!(windows("file:///d:/"), Ok("d:\\".into()));
    }

    #[test]
    fn windows_unc_shares_from_the_host_or_four_slashes() {
        for uri in [
            "file://server/share/fmu/resources",
            "file:////server/share/fmu/resources",
        ] {
            assert_eq!(
                windows(uri),
                Ok("\\\\server\\share\\fmu\\resources".into()),
                "{uri}"
            );
        }
    }

    #[test]
    fn windows_needs_a_drive_or_a_share() {
        for uri in [
            "file:///tmp/x",
            "file:relative/x",
            "file:///C/x",
            "file:///CD:/x",
        ] {
            assert!(
                matches!(windows(uri), Err(UriError::NotAbsolute(_))),
                "{uri}"
            );
        }
    }

    #[test]
    fn paths_round_trip_through_their_uris() {
        for path in ["/tmp/a dir/ré#sources", "/", "/x/%41"] {
            let uri = encode(path.as_bytes(), PathStyle::Unix);
            assert_eq!(unix(&uri), Ok(path.into()), "{uri}");
        }
        assert_eq!(
            encode(b"/tmp/a dir/r\xC3\xA9#sources", PathStyle::Unix),
            "file:///tmp/a%20dir/r%C3%A9%23sources"
        );
        for (path, uri) in [
            (
                "C:\\Users\\me\\a dir\\resources",
                "file:///C:/Users/me/a%20dir/resources",
            ),
            ("\\\\server\\share\\fmu", "file://server/share/fmu"),
            ("\\\\?\\C:\\long\\path", "file:///C:/long/path"),
            ("\\\\?\\UNC\\server\\share\\x", "file://server/share/x"),
        ] {
            assert_eq!(encode(path.as_bytes(), PathStyle::Windows), uri, "{path}");
            let back = windows(uri).unwrap();
            let expected = path
                .trim_start_matches("\\\\?\\UNC\\")
                .trim_start_matches("\\\\?\\");
            if path.starts_with("\\\\?\\UNC\\") {
                assert_eq!(back, format!("\\\\{expected}"));
            } else {
                assert_eq!(back, expected);
            }
        }
    }
}
