//! Keystores for the DDS Security tests, made by the project's own scripts
//! (`scripts/security/`), so the tests load exactly what the scripts write.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::graph::workspace;

/// A temporary SROS2 keystore (removed on drop).
pub struct Keystore {
    dir: PathBuf,
}

/// Runs `scripts/security/<script> args…`; panics with its output when it fails.
pub fn script(script: &str, args: &[&str]) {
    let path = workspace().join("scripts/security").join(script);
    let out = Command::new(&path)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        out.status.success(),
        "{script} {args:?} failed: {}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

impl Keystore {
    /// A keystore whose governance covers `domain`, with `enclaves`: each a name and its
    /// permissions XML (None: SROS2's default, everything allowed).
    pub fn create(domain: u16, enclaves: &[(&str, Option<&Path>)]) -> Keystore {
        let dir = std::env::temp_dir().join(format!(
            "graph-keystore-{domain}-{}-{}",
            std::process::id(),
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_nanos())
        ));
        let d = domain.to_string();
        let k = dir.display().to_string();
        script("create_keystore.sh", &[&k, "--domain", &d]);
        let ks = Keystore { dir };
        for (name, permissions) in enclaves {
            ks.enclave(domain, name, *permissions);
        }
        ks
    }

    /// Adds enclave `name` (permissions XML `permissions`, or SROS2's default).
    pub fn enclave(&self, domain: u16, name: &str, permissions: Option<&Path>) {
        let d = domain.to_string();
        let k = self.dir.display().to_string();
        let mut args = vec![k.as_str(), name, "--domain", d.as_str()];
        let p;
        if let Some(file) = permissions {
            p = file.display().to_string();
            args.extend(["--permissions", p.as_str()]);
        }
        script("create_enclave.sh", &args);
    }

    /// The keystore's root (`ROS_SECURITY_KEYSTORE`).
    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// The folder of enclave `name`.
    pub fn enclave_dir(&self, name: &str) -> PathBuf {
        self.dir.join("enclaves").join(name.trim_start_matches('/'))
    }
}

impl Drop for Keystore {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}
