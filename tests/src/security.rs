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
        let dir = fresh_dir(domain);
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

impl Keystore {
    /// The project's keystore (`scripts/security/project_keystore.sh`): enclave `/evolver`
    /// and `<ns>/arena_sim`, `<ns>/snn_controller` for each of `workers`, with the permissions
    /// `graph_permissions` generates from the topic table.
    pub fn project(domain: u16, workers: &[&str]) -> Keystore {
        let dir = fresh_dir(domain);
        let perm = crate::built_binary("graph_permissions", false, "graph_runtime")
            .unwrap_or_else(|e| panic!("{e}"));
        let path = workspace().join("scripts/security/project_keystore.sh");
        let out = Command::new(&path)
            .arg(&dir)
            .args([
                "--workers",
                &workers.join(","),
                "--domain",
                &domain.to_string(),
            ])
            .env("GRAPH_PERMISSIONS", perm)
            .output()
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(
            out.status.success(),
            "project_keystore.sh failed: {}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        Keystore { dir }
    }

    /// The environment of a node under Enforce with this keystore (its enclave given apart,
    /// by `--enclave` or [`Keystore::env_with_enclave`]).
    pub fn env(&self) -> Vec<(&'static str, String)> {
        vec![
            ("ROS_SECURITY_ENABLE", "true".into()),
            ("ROS_SECURITY_STRATEGY", "Enforce".into()),
            ("ROS_SECURITY_KEYSTORE", self.dir.display().to_string()),
        ]
    }

    /// [`Keystore::env`] with `ROS_SECURITY_ENCLAVE_OVERRIDE=enclave`.
    pub fn env_with_enclave(&self, enclave: &str) -> Vec<(&'static str, String)> {
        let mut env = self.env();
        env.push(("ROS_SECURITY_ENCLAVE_OVERRIDE", enclave.into()));
        env
    }

    /// Security options for an in-process node of enclave `enclave` (Enforce).
    pub fn options(&self, enclave: &str) -> graph_runtime::SecurityOptions {
        graph_runtime::SecurityOptions {
            enabled: true,
            strategy: graph_runtime::SecurityStrategy::Enforce,
            keystore: Some(self.dir.clone()),
            enclave_override: Some(enclave.to_owned()),
            enclave_arg: None,
        }
    }
}

fn fresh_dir(domain: u16) -> PathBuf {
    std::env::temp_dir().join(format!(
        "graph-keystore-{domain}-{}-{}",
        std::process::id(),
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos())
    ))
}

/// Borrowed `(name, value)` pairs for [`crate::Proc::spawn`].
pub fn env_refs<'a>(env: &'a [(&'static str, String)]) -> Vec<(&'static str, &'a str)> {
    env.iter().map(|(k, v)| (*k, v.as_str())).collect()
}

/// A secured worker pair in `namespace`: `arena_sim_node` and `snn_controller_node run` with
/// enclaves `<namespace>/arena_sim` and `<namespace>/snn_controller` (given as
/// `--ros-args --enclave`, as a launch file does), under Enforce.
pub fn secured_pair(
    keystore: &Keystore,
    domain: u16,
    namespace: &str,
    sim_extra: &[&str],
    ctl_extra: &[&str],
) -> Result<(crate::Proc, crate::Proc), crate::ProcError> {
    let env = keystore.env();
    let prefix = namespace.trim_end_matches('/');
    let start = |name: &str, mut args: Vec<String>, enclave: String| {
        args.extend(crate::graph::graph_args(domain, namespace));
        args.extend(["--enclave".to_string(), enclave]);
        let spawn = || crate::Proc::spawn(name, &crate::graph::bin(name)?, &args, &env_refs(&env));
        let p = spawn()?;
        match p.json_line(crate::graph::STARTUP, "a secured node's ready line") {
            Ok(_) => Ok(p),
            // rustdds 0.15.1 could deadlock a secured participant while it started (about 1
            // start in 30 under load: a lock-order deadlock between the spinner's first
            // reader and the first topic, which GraphNode::start now avoids; see "Two rustdds
            // deadlocks" in docs/model-notes/graph.md). A supervisor would restart such a node;
            // so does this, once, saying so, as a guard. A second hang fails the test.
            Err(crate::ProcError::Timeout { threads, .. }) => {
                eprintln!("{name}: no ready line (threads: {threads}); started again once");
                drop(p);
                let p = spawn()?;
                p.json_line(crate::graph::STARTUP, "a secured node's ready line (again)")?;
                Ok(p)
            }
            Err(e) => Err(e),
        }
    };
    let sim = start(
        "arena_sim_node",
        crate::graph::strings(sim_extra),
        format!("{prefix}/arena_sim"),
    )?;
    let mut ctl = vec!["run".to_string()];
    ctl.extend(crate::graph::strings(ctl_extra));
    let ctl = start(
        "snn_controller_node",
        ctl,
        format!("{prefix}/snn_controller"),
    )?;
    Ok((sim, ctl))
}
