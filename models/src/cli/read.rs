//! Reading user files with a size limit: a mission file or a point file is
//! small, and `/dev/zero` must end in an error, not in memory exhaustion.

use std::io::Read;
use std::path::Path;

/// The file's text, refused past `limit` bytes or when it is not UTF-8;
/// `-` reads standard input. `shown` names the file in messages.
pub fn read_bounded(path: &Path, limit: u64, shown: &str) -> Result<String, String> {
    let mut bytes = Vec::new();
    let read = if path.as_os_str() == "-" {
        std::io::stdin().take(limit + 1).read_to_end(&mut bytes)
    } else {
        std::fs::File::open(path)
            .map_err(|e| format!("cannot read {shown}: {e}"))?
            .take(limit + 1)
            .read_to_end(&mut bytes)
    };
    read.map_err(|e| format!("cannot read {shown}: {e}"))?;
    if bytes.len() as u64 > limit {
        return Err(format!(
            "{shown} is larger than {limit} bytes; refusing to read it"
        ));
    }
    String::from_utf8(bytes).map_err(|_| format!("{shown} is not UTF-8 text"))
}
