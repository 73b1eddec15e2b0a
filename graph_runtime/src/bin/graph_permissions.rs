//! Prints the DDS Security permissions document of one of the project's enclaves, generated
//! from the topic table (`snn_msgs::topics`); `scripts/security/project_keystore.sh` signs it
//! into the keystore.
//!
//! ```text
//! graph_permissions --enclave /w0/arena_sim --role arena_sim --namespace /w0 --domain 7
//! graph_permissions --enclave /evolver --role evolver --namespace /w0 --namespace /w1
//! graph_permissions --enclave /w0/limited --role evolver --namespace /w0 --omit snn_controller/set_genome
//! ```

use clap::Parser;
use graph_runtime::permissions::{Grant, Role};

/// Prints a permissions XML for one enclave of the project.
#[derive(Debug, Parser)]
#[command(name = "graph_permissions")]
struct Cli {
    /// Enclave name (the certificate's CN), e.g. /w0/arena_sim.
    #[arg(long)]
    enclave: String,
    /// arena_sim | snn_controller | evolver.
    #[arg(long)]
    role: Role,
    /// Namespace(s) the node runs in (the evolver: one per worker pair). Default /.
    #[arg(long = "namespace")]
    namespaces: Vec<String>,
    /// Domain id or MIN-MAX range.
    #[arg(long, default_value = "0")]
    domain: String,
    /// A topic or service (relative name, e.g. snn_controller/set_genome) to leave out.
    #[arg(long)]
    omit: Vec<String>,
    /// Validity start (the keystore script puts the certificate's dates here).
    #[arg(long, default_value = "2000-01-01T00:00:00")]
    not_before: String,
    /// Validity end.
    #[arg(long, default_value = "2100-01-01T00:00:00")]
    not_after: String,
}

fn main() {
    let cli = Cli::parse();
    let mut ns: Vec<&str> = cli.namespaces.iter().map(String::as_str).collect();
    if ns.is_empty() {
        ns.push("/");
    }
    let omit: Vec<&str> = cli.omit.iter().map(String::as_str).collect();
    let grant = Grant::without(cli.role, &ns, &omit);
    print!(
        "{}",
        grant.to_xml(&cli.enclave, &cli.domain, &cli.not_before, &cli.not_after)
    );
}
