//! File helpers of the commands: genome loading, output directories, atomic writes.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use anyhow::{bail, Context};
use snn_network::genome::{Genome, SiteRule, MAX_GENOME_JSON_BYTES};

/// Reads and validates a genome JSON file with the connection sites of `sites` (the
/// reading's) legal, refusing files over the genome size limit before reading them.
pub fn load_genome(path: &Path, sites: SiteRule) -> anyhow::Result<Genome> {
    let size = fs::metadata(path)
        .with_context(|| format!("cannot read genome file {}", path.display()))?
        .len();
    if size > MAX_GENOME_JSON_BYTES as u64 {
        bail!(
            "genome file {} is {size} bytes; at most {MAX_GENOME_JSON_BYTES} are accepted",
            path.display()
        );
    }
    let text = fs::read_to_string(path)
        .with_context(|| format!("cannot read genome file {}", path.display()))?;
    Genome::from_json(&text, sites).with_context(|| format!("invalid genome in {}", path.display()))
}

/// Makes sure `dir` exists and is empty, unless `force` allows writing into a non-empty one.
pub fn prepare_out_dir(dir: &Path, force: bool) -> anyhow::Result<()> {
    if dir.exists() {
        if !dir.is_dir() {
            bail!("--out {} exists and is not a directory", dir.display());
        }
        let non_empty = fs::read_dir(dir)
            .with_context(|| format!("cannot list --out {}", dir.display()))?
            .next()
            .is_some();
        if non_empty && !force {
            bail!(
                "--out {} is not empty; pass --force to overwrite its files",
                dir.display()
            );
        }
    } else {
        fs::create_dir_all(dir)
            .with_context(|| format!("cannot create --out {}", dir.display()))?;
    }
    Ok(())
}

/// Writes `bytes` to `path` atomically: a temporary file in the same directory, synced,
/// then renamed over `path`. The temporary name holds the process id and a counter, so two
/// processes (or threads) writing the same path never write into one temporary file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let tmp = temp_sibling(path);
    let mut file =
        fs::File::create(&tmp).with_context(|| format!("cannot create {}", tmp.display()))?;
    file.write_all(bytes)
        .and_then(|()| file.sync_all())
        .with_context(|| format!("cannot write {}", tmp.display()))?;
    drop(file);
    fs::rename(&tmp, path)
        .with_context(|| format!("cannot rename {} to {}", tmp.display(), path.display()))
}

/// A fresh temporary name beside `path`: `.<name>.<pid>-<n>.tmp`.
pub fn temp_sibling(path: &Path) -> PathBuf {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    path.with_file_name(format!(".{name}.{}-{n}.tmp", std::process::id()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn out_dir_must_be_empty_unless_forced() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("run");
        prepare_out_dir(&out, false).unwrap();
        assert!(out.is_dir());
        write_atomic(&out.join("a.txt"), b"one").unwrap();
        assert_eq!(fs::read(out.join("a.txt")).unwrap(), b"one");
        let names: Vec<_> = fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["a.txt"], "no temporary file is left");
        let err = prepare_out_dir(&out, false).unwrap_err().to_string();
        assert!(err.contains("not empty"), "{err}");
        prepare_out_dir(&out, true).unwrap();
        write_atomic(&out.join("a.txt"), b"two").unwrap();
        assert_eq!(fs::read(out.join("a.txt")).unwrap(), b"two");
    }

    #[test]
    fn bad_genome_files_are_reported() {
        let dir = tempfile::tempdir().unwrap();
        let missing = load_genome(&dir.path().join("none.json"), SiteRule::NoIo)
            .unwrap_err()
            .to_string();
        assert!(missing.contains("cannot read genome file"), "{missing}");
        let bad = dir.path().join("bad.json");
        fs::write(&bad, "{\"version\": 1}").unwrap();
        let err = format!("{:#}", load_genome(&bad, SiteRule::NoIo).unwrap_err());
        assert!(err.contains("invalid genome"), "{err}");
    }
}
