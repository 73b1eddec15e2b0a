//! SROS2-style DDS Security settings, as rcl reads them: `ROS_SECURITY_ENABLE`,
//! `ROS_SECURITY_STRATEGY`, `ROS_SECURITY_KEYSTORE`, `ROS_SECURITY_ENCLAVE_OVERRIDE` and
//! `--ros-args --enclave`, and the enclave folder they select in an SROS2 keystore
//! (`<keystore>/enclaves/<enclave>/`, six files: see [`ENCLAVE_FILES`]).
//!
//! rcl's rules, followed here:
//! - security is on only when `ROS_SECURITY_ENABLE` is exactly `true`;
//! - the strategy is Enforce only when `ROS_SECURITY_STRATEGY` is exactly `Enforce`,
//!   Permissive otherwise;
//! - the enclave is `ROS_SECURITY_ENCLAVE_OVERRIDE` when set and non-empty, else the
//!   `--enclave` argument, else `/`. (`ROS_SECURITY_ENCLAVE`, the name issue 12 uses, is read
//!   as the same override when the rcl name is unset.)
//! - under Enforce, no keystore, no enclave folder or a missing file stops the node; under
//!   Permissive the node warns and runs without security (rmw_fastrtps does the same when a
//!   file is missing). A file that is present but unreadable or not what it should be stops
//!   the node under both strategies, with a message naming it.
//!
//! The DDS side needs the cargo feature `security` (rustdds' builtin plugins). A binary built
//! without it refuses to start under Enforce and runs unsecured, with a warning, under
//! Permissive.

use std::fmt;
use std::path::{Path, PathBuf};

use crate::GraphError;

/// What rcl calls the enforcement policy.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SecurityStrategy {
    /// Run without security (with a warning) when the keystore files are not found.
    #[default]
    Permissive,
    /// Refuse to start without security.
    Enforce,
}

impl fmt::Display for SecurityStrategy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            SecurityStrategy::Permissive => "Permissive",
            SecurityStrategy::Enforce => "Enforce",
        })
    }
}

/// The security settings of one node, from the environment and `--ros-args --enclave`.
///
/// ```
/// use graph_runtime::{SecurityOptions, SecurityStrategy};
/// let env = |name: &str| match name {
///     "ROS_SECURITY_ENABLE" => Some("true".to_owned()),
///     "ROS_SECURITY_STRATEGY" => Some("Enforce".to_owned()),
///     "ROS_SECURITY_KEYSTORE" => Some("/ks".to_owned()),
///     _ => None,
/// };
/// let sec = SecurityOptions::from_lookup(env).with_enclave_arg(Some("/w0/arena_sim"));
/// assert!(sec.enabled);
/// assert_eq!(sec.strategy, SecurityStrategy::Enforce);
/// assert_eq!(sec.enclave(), "/w0/arena_sim");
/// assert_eq!(sec.enclave_dir().unwrap(), std::path::Path::new("/ks/enclaves/w0/arena_sim"));
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct SecurityOptions {
    /// `ROS_SECURITY_ENABLE=true`.
    pub enabled: bool,
    /// `ROS_SECURITY_STRATEGY`.
    pub strategy: SecurityStrategy,
    /// `ROS_SECURITY_KEYSTORE` (non-empty).
    pub keystore: Option<PathBuf>,
    /// `ROS_SECURITY_ENCLAVE_OVERRIDE` (or `ROS_SECURITY_ENCLAVE`), non-empty.
    pub enclave_override: Option<String>,
    /// `--ros-args --enclave NAME`.
    pub enclave_arg: Option<String>,
}

/// The six files of an enclave folder, as rmw_dds_common names them, with what each must be.
pub const ENCLAVE_FILES: [(&str, FileKind); 6] = [
    ("identity_ca.cert.pem", FileKind::Certificate),
    ("cert.pem", FileKind::Certificate),
    ("key.pem", FileKind::PrivateKey),
    ("permissions_ca.cert.pem", FileKind::Certificate),
    ("governance.p7s", FileKind::SignedDocument),
    ("permissions.p7s", FileKind::SignedDocument),
];

/// What a keystore file holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// A PEM X.509 certificate.
    Certificate,
    /// A PEM private key (unencrypted: rustdds cannot decrypt one).
    PrivateKey,
    /// An S/MIME signed XML document (governance or permissions).
    SignedDocument,
}

impl FileKind {
    fn check(self, text: &str) -> Result<(), &'static str> {
        let ok = match self {
            FileKind::Certificate => text.contains("-----BEGIN CERTIFICATE-----"),
            FileKind::PrivateKey => {
                if text.contains("-----BEGIN ENCRYPTED PRIVATE KEY-----") {
                    return Err("an encrypted private key (rustdds reads only unencrypted keys)");
                }
                text.contains("PRIVATE KEY-----")
            }
            FileKind::SignedDocument => {
                text.contains("MIME-Version") && text.contains("pkcs7-signature")
            }
        };
        if ok {
            Ok(())
        } else {
            Err(match self {
                FileKind::Certificate => "no PEM certificate in it",
                FileKind::PrivateKey => "no PEM private key in it",
                FileKind::SignedDocument => {
                    "not an S/MIME signed document (openssl smime -sign -text)"
                }
            })
        }
    }
}

/// The outcome of resolving a node's security settings.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SecurityPlan {
    /// Security off (not enabled, or Permissive without a usable keystore; the warning says
    /// why).
    Off {
        /// Why security is off although it was enabled (`None` when it was not enabled).
        warning: Option<String>,
    },
    /// Use the enclave folder (all six files present and of the right kind).
    Enclave(PathBuf),
}

impl SecurityOptions {
    /// Reads the process environment.
    pub fn from_process() -> SecurityOptions {
        SecurityOptions::from_lookup(|name| std::env::var(name).ok())
    }

    /// Reads the variables through `lookup`.
    pub fn from_lookup(lookup: impl Fn(&str) -> Option<String>) -> SecurityOptions {
        let non_empty = |name: &str| lookup(name).filter(|v| !v.is_empty());
        SecurityOptions {
            enabled: lookup("ROS_SECURITY_ENABLE").as_deref() == Some("true"),
            strategy: match lookup("ROS_SECURITY_STRATEGY").as_deref() {
                Some("Enforce") => SecurityStrategy::Enforce,
                _ => SecurityStrategy::Permissive,
            },
            keystore: non_empty("ROS_SECURITY_KEYSTORE").map(PathBuf::from),
            enclave_override: non_empty("ROS_SECURITY_ENCLAVE_OVERRIDE")
                .or_else(|| non_empty("ROS_SECURITY_ENCLAVE")),
            enclave_arg: None,
        }
    }

    /// Sets the `--enclave` argument (when given).
    pub fn with_enclave_arg(mut self, enclave: Option<&str>) -> SecurityOptions {
        if let Some(e) = enclave {
            self.enclave_arg = Some(e.to_owned());
        }
        self
    }

    /// The enclave name: the override variable, else `--enclave`, else `/`.
    pub fn enclave(&self) -> &str {
        self.enclave_override
            .as_deref()
            .or(self.enclave_arg.as_deref())
            .unwrap_or("/")
    }

    /// `<keystore>/enclaves/<enclave>` (None without a keystore).
    pub fn enclave_dir(&self) -> Option<PathBuf> {
        let keystore = self.keystore.as_ref()?;
        let mut dir = keystore.join("enclaves");
        for part in self.enclave().split('/').filter(|p| !p.is_empty()) {
            dir.push(part);
        }
        Some(dir)
    }

    /// Decides what the node does: no security, or the enclave folder to load. Under Enforce
    /// every missing piece is an error naming it; under Permissive a missing keystore, folder
    /// or file turns security off with a warning. A file that is there but unreadable or of the
    /// wrong kind is an error under both.
    pub fn plan(&self) -> Result<SecurityPlan, GraphError> {
        if !self.enabled {
            return Ok(SecurityPlan::Off { warning: None });
        }
        validate_enclave_name(self.enclave())?;
        let enforce = self.strategy == SecurityStrategy::Enforce;
        let missing = |what: String, path: Option<PathBuf>| {
            if enforce {
                Err(GraphError::Security {
                    path,
                    reason: format!(
                        "{what} (ROS_SECURITY_STRATEGY=Enforce: not starting without security)"
                    ),
                })
            } else {
                Ok(SecurityPlan::Off {
                    warning: Some(format!(
                        "{what}; ROS_SECURITY_STRATEGY is Permissive, so this node runs WITHOUT DDS security"
                    )),
                })
            }
        };
        let Some(dir) = self.enclave_dir() else {
            return missing(
                "ROS_SECURITY_ENABLE=true but ROS_SECURITY_KEYSTORE is not set".into(),
                None,
            );
        };
        if !dir.is_dir() {
            return missing(
                format!(
                    "enclave {:?} has no folder {}",
                    self.enclave(),
                    dir.display()
                ),
                Some(dir),
            );
        }
        for (name, kind) in ENCLAVE_FILES {
            let path = dir.join(name);
            let text = match std::fs::read(&path) {
                Ok(bytes) => bytes,
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                    return missing(
                        format!("keystore file {} is missing", path.display()),
                        Some(path),
                    )
                }
                Err(e) => {
                    return Err(GraphError::Security {
                        reason: format!("cannot read keystore file {}: {e}", path.display()),
                        path: Some(path),
                    })
                }
            };
            if let Err(why) = kind.check(&String::from_utf8_lossy(&text)) {
                return Err(GraphError::Security {
                    reason: format!("keystore file {} is broken: {why}", path.display()),
                    path: Some(path),
                });
            }
        }
        Ok(SecurityPlan::Enclave(dir))
    }
}

/// rcl's enclave name rules (those of a namespace): absolute, `/`-separated tokens of
/// letters, digits and `_`, not starting with a digit, no empty token.
fn validate_enclave_name(name: &str) -> Result<(), GraphError> {
    let bad = |why: &str| {
        Err(GraphError::Security {
            path: None,
            reason: format!("invalid enclave name {name:?}: {why}"),
        })
    };
    let Some(rest) = name.strip_prefix('/') else {
        return bad("it must start with /");
    };
    if rest.is_empty() {
        return Ok(());
    }
    for token in rest.split('/') {
        if token.is_empty() {
            return bad("empty token (// or a trailing /)");
        }
        if token.starts_with(|c: char| c.is_ascii_digit()) {
            return bad("a token starts with a digit");
        }
        if !token.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return bad("only letters, digits and _ between the slashes");
        }
    }
    Ok(())
}

/// Applies `plan` to a participant builder: the builtin plugins on the enclave's files.
#[cfg(feature = "security")]
pub(crate) fn configure(
    builder: rustdds::DomainParticipantBuilder,
    plan: &SecurityPlan,
    _opts: &SecurityOptions,
) -> Result<rustdds::DomainParticipantBuilder, GraphError> {
    Ok(match plan {
        SecurityPlan::Off { .. } => builder,
        SecurityPlan::Enclave(dir) => builder.builtin_security(
            rustdds::DomainParticipantSecurityConfigFiles::with_ros_default_names(
                dir,
                String::new(),
            ),
        ),
    })
}

/// Without the `security` feature: Enforce refuses, Permissive runs unsecured.
#[cfg(not(feature = "security"))]
pub(crate) fn configure(
    builder: rustdds::DomainParticipantBuilder,
    plan: &SecurityPlan,
    opts: &SecurityOptions,
) -> Result<rustdds::DomainParticipantBuilder, GraphError> {
    match plan {
        SecurityPlan::Off { .. } => Ok(builder),
        SecurityPlan::Enclave(dir) if opts.strategy == SecurityStrategy::Enforce => {
            Err(GraphError::Security {
                path: Some(dir.clone()),
                reason: "ROS_SECURITY_ENABLE=true with ROS_SECURITY_STRATEGY=Enforce, but this binary was built without the cargo feature `security`".into(),
            })
        }
        SecurityPlan::Enclave(_) => {
            tracing::warn!("ROS_SECURITY_ENABLE=true, but this binary was built without the cargo feature `security`: running WITHOUT DDS security (Permissive)");
            Ok(builder)
        }
    }
}

/// The enclave file a rustdds security error is about, from its wording (rustdds' errors name
/// the document, not the file): `None` when it cannot tell.
pub(crate) fn file_named_by(error: &str) -> Option<&'static str> {
    let e = error.to_ascii_lowercase();
    [
        ("permissions certificate", "permissions_ca.cert.pem"),
        ("permissions ca", "permissions_ca.cert.pem"),
        ("local permissions", "permissions.p7s"),
        ("participant permissions", "permissions.p7s"),
        ("permissions document", "permissions.p7s"),
        ("no valid grants", "permissions.p7s"),
        ("governance", "governance.p7s"),
        ("domain rule", "governance.p7s"),
        ("identity ca", "identity_ca.cert.pem"),
        ("private key", "key.pem"),
        ("identity certificate", "cert.pem"),
    ]
    .into_iter()
    .find(|(words, _)| e.contains(words))
    .map(|(_, file)| file)
}

/// Whether this build has DDS security (the cargo feature `security`).
pub const SECURITY_BUILT: bool = cfg!(feature = "security");

/// The paths of the enclave's six files, in [`ENCLAVE_FILES`] order.
pub fn enclave_files(dir: &Path) -> Vec<PathBuf> {
    ENCLAVE_FILES.iter().map(|(n, _)| dir.join(n)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts(pairs: &[(&str, &str)]) -> SecurityOptions {
        let owned: Vec<(String, String)> = pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        SecurityOptions::from_lookup(move |name| {
            owned
                .iter()
                .find(|(k, _)| k == name)
                .map(|(_, v)| v.clone())
        })
    }

    #[test]
    fn rcl_spellings_only() {
        assert!(!opts(&[("ROS_SECURITY_ENABLE", "TRUE")]).enabled);
        assert!(!opts(&[("ROS_SECURITY_ENABLE", "1")]).enabled);
        assert!(opts(&[("ROS_SECURITY_ENABLE", "true")]).enabled);
        assert_eq!(
            opts(&[("ROS_SECURITY_STRATEGY", "enforce")]).strategy,
            SecurityStrategy::Permissive
        );
        assert_eq!(
            opts(&[("ROS_SECURITY_STRATEGY", "Enforce")]).strategy,
            SecurityStrategy::Enforce
        );
    }

    #[test]
    fn override_wins_over_the_argument() {
        let o = opts(&[("ROS_SECURITY_ENCLAVE_OVERRIDE", "/evolver")])
            .with_enclave_arg(Some("/w0/arena_sim"));
        assert_eq!(o.enclave(), "/evolver");
        let o = opts(&[("ROS_SECURITY_ENCLAVE_OVERRIDE", "")]).with_enclave_arg(Some("/a"));
        assert_eq!(o.enclave(), "/a");
        assert_eq!(opts(&[]).enclave(), "/");
        let o = opts(&[("ROS_SECURITY_KEYSTORE", "/k")]);
        assert_eq!(o.enclave_dir().unwrap(), Path::new("/k/enclaves"));
    }

    #[test]
    fn disabled_is_off_without_a_warning() {
        assert_eq!(
            opts(&[("ROS_SECURITY_KEYSTORE", "/nonexistent")])
                .plan()
                .unwrap(),
            SecurityPlan::Off { warning: None }
        );
    }

    #[test]
    fn enforce_names_what_is_missing_permissive_warns() {
        let dir = std::env::temp_dir().join(format!("graph-sec-unit-{}", std::process::id()));
        let enclave = dir.join("enclaves").join("sim");
        std::fs::create_dir_all(&enclave).unwrap();
        let ks = dir.display().to_string();
        let base = [
            ("ROS_SECURITY_ENABLE", "true"),
            ("ROS_SECURITY_KEYSTORE", ks.as_str()),
            ("ROS_SECURITY_ENCLAVE_OVERRIDE", "/sim"),
        ];
        let mut enforce = base.to_vec();
        enforce.push(("ROS_SECURITY_STRATEGY", "Enforce"));
        let err = opts(&enforce).plan().unwrap_err().to_string();
        assert!(
            err.contains("identity_ca.cert.pem") && err.contains("missing"),
            "{err}"
        );
        match opts(&base).plan().unwrap() {
            SecurityPlan::Off { warning: Some(w) } => assert!(w.contains("WITHOUT"), "{w}"),
            other => panic!("{other:?}"),
        }
        // A present but broken file stops the node under both strategies.
        for (name, _) in ENCLAVE_FILES {
            std::fs::write(enclave.join(name), "junk").unwrap();
        }
        for o in [opts(&enforce), opts(&base)] {
            let err = o.plan().unwrap_err().to_string();
            assert!(
                err.contains("identity_ca.cert.pem") && err.contains("broken"),
                "{err}"
            );
        }
        let mut unknown = enforce.clone();
        unknown[2] = ("ROS_SECURITY_ENCLAVE_OVERRIDE", "/nope");
        let err = opts(&unknown).plan().unwrap_err().to_string();
        assert!(err.contains("enclaves/nope"), "{err}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn rustdds_errors_are_mapped_to_their_file() {
        let e =
            "Not allowed by security: Validating local permissions failed: ConfigError Pkcs7(..)";
        assert_eq!(file_named_by(e), Some("permissions.p7s"));
        assert_eq!(
            file_named_by("Failed to read the identity CA certificate"),
            Some("identity_ca.cert.pem")
        );
        assert_eq!(file_named_by("something else"), None);
    }

    #[test]
    fn enclave_names_follow_namespace_rules() {
        assert!(validate_enclave_name("/").is_ok());
        assert!(validate_enclave_name("/w0/arena_sim").is_ok());
        assert!(validate_enclave_name("w0").is_err());
        assert!(validate_enclave_name("/w0/").is_err());
        assert!(validate_enclave_name("/0w").is_err());
        assert!(validate_enclave_name("/a/../b").is_err());
    }
}
