//! The graph options every node binary accepts (feature `cli`): `--domain-id`, `--discovery`,
//! `--service-mapping` as a clap [`GraphArgs`] to flatten into the binary's own parser, and
//! [`parse_node_cli`], which splits off `--ros-args`, runs clap on the rest and resolves one
//! [`GraphOptions`] (defaults < environment < `--ros-args` < these options).

use crate::{
    parse_domain_id, DiscoveryRange, EnvSettings, GraphError, GraphOptions, RosArgs,
    ServiceMappingKind,
};

/// Graph options on the command line; `#[command(flatten)]` it into a binary's parser.
///
/// ```
/// use clap::Parser;
/// #[derive(Parser)]
/// struct Cli {
///     #[command(flatten)]
///     graph: graph_runtime::cli::GraphArgs,
///     #[arg(long, default_value = "frame")]
///     input: String,
/// }
/// let cli = Cli::try_parse_from(["ctl", "--domain-id", "9", "--discovery", "subnet"]).unwrap();
/// assert_eq!(cli.graph.domain_id, Some(9));
/// assert!(Cli::try_parse_from(["ctl", "--domain-id", "300"]).is_err());
/// ```
#[derive(Debug, Clone, Default, PartialEq, clap::Args)]
pub struct GraphArgs {
    /// ROS domain id 0..=232 (overrides ROS_DOMAIN_ID).
    #[arg(long, value_parser = domain_id_arg)]
    pub domain_id: Option<u16>,
    /// Discovery range OFF | LOCALHOST | SUBNET (overrides ROS_AUTOMATIC_DISCOVERY_RANGE; default LOCALHOST).
    #[arg(long)]
    pub discovery: Option<DiscoveryRange>,
    /// Service mapping: enhanced (default) | cyclone (for rmw_cyclonedds peers).
    #[arg(long)]
    pub service_mapping: Option<ServiceMappingKind>,
    /// SROS2 security enclave (as `--ros-args --enclave`; ROS_SECURITY_ENCLAVE_OVERRIDE wins).
    /// Used when ROS_SECURITY_ENABLE=true.
    #[arg(long)]
    pub enclave: Option<String>,
}

fn domain_id_arg(text: &str) -> Result<u16, GraphError> {
    parse_domain_id(text, "--domain-id")
}

/// A clap value parser: a whole number of milliseconds, at least `MIN`; the error says the
/// valid range (no value is silently raised to the minimum).
///
/// ```
/// use graph_runtime::cli::millis_at_least;
/// assert_eq!(millis_at_least::<2>("200"), Ok(200));
/// assert_eq!(millis_at_least::<2>("0").unwrap_err(), "0 ms is too short: expected 2 ms or more");
/// assert!(millis_at_least::<1>("-3").unwrap_err().contains("1 ms or more"));
/// ```
pub fn millis_at_least<const MIN: u64>(text: &str) -> Result<u64, String> {
    match text.parse::<u64>() {
        Ok(v) if v >= MIN => Ok(v),
        Ok(v) => Err(format!("{v} ms is too short: expected {MIN} ms or more")),
        Err(_) => Err(format!(
            "`{text}` is not a whole number of milliseconds: expected {MIN} ms or more"
        )),
    }
}

/// A clap value parser: seconds, a finite number ≥ 0.
///
/// ```
/// use graph_runtime::cli::seconds_non_negative;
/// assert_eq!(seconds_non_negative("0"), Ok(0.0));
/// assert!(seconds_non_negative("-1").unwrap_err().contains("0 or more"));
/// ```
pub fn seconds_non_negative(text: &str) -> Result<f64, String> {
    seconds_in(text, 0.0)
}

/// A clap value parser for a timeout: seconds, a finite number ≥ 0.01.
///
/// ```
/// use graph_runtime::cli::timeout_seconds;
/// assert_eq!(timeout_seconds("3"), Ok(3.0));
/// assert!(timeout_seconds("0").unwrap_err().contains("0.01 or more"));
/// ```
pub fn timeout_seconds(text: &str) -> Result<f64, String> {
    seconds_in(text, 0.01)
}

fn seconds_in(text: &str, min: f64) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= min => Ok(v),
        _ => Err(format!(
            "`{text}` is not a valid number of seconds: expected a finite number, {min} or more"
        )),
    }
}

impl GraphArgs {
    /// Applies these explicit options over `opts`.
    pub fn apply(&self, opts: GraphOptions) -> GraphOptions {
        let mut opts = opts
            .with_domain_id(self.domain_id)
            .with_discovery(self.discovery)
            .with_service_mapping(self.service_mapping);
        if let Some(enclave) = &self.enclave {
            opts.security.enclave_arg = Some(enclave.clone());
        }
        opts
    }
}

/// Why a node's command line was not accepted.
#[derive(Debug, thiserror::Error)]
pub enum NodeCliError {
    /// A `--ros-args` problem or a bad environment variable.
    #[error(transparent)]
    Graph(#[from] GraphError),
    /// clap's own error (also `--help` and `--version`: call `.exit()` on it in `main`).
    #[error(transparent)]
    Clap(#[from] clap::Error),
}

/// Parses `argv` (program name first): `--ros-args` sections by [`crate::split_ros_args`] (with
/// each `--params-file` read for this node), each `-p name:=value` as the option it names
/// (`crate::parameters`: an undeclared one is refused), the rest by `C`. Returns the parsed `C`, the ROS arguments, and the parameters the
/// node declares: each option of the chosen (sub)command with its value.
pub fn parse_with_parameters<C, I, S>(
    argv: I,
    default_node_name: &str,
) -> Result<(C, RosArgs, crate::Parameters), NodeCliError>
where
    C: clap::Parser,
    I: IntoIterator<Item = S>,
    S: Into<String>,
{
    let mut argv = argv.into_iter().map(Into::into);
    let program = argv.next().unwrap_or_else(|| default_node_name.to_owned());
    let (app_args, mut ros) = crate::split_ros_args(argv)?;
    ros.read_params_files(default_node_name)?;
    let node = ros.node_name.as_deref().unwrap_or(default_node_name);
    let command = C::command();
    let with = crate::parameters::parameters_as_options(
        &command,
        program,
        app_args,
        &ros.parameters,
        node,
    )?;
    // An option written on the command line comes after the one a parameter set: it wins.
    let command = match &with.subcommand {
        Some(s) => command.mut_subcommand(s, |c| c.args_override_self(true)),
        None => command.args_override_self(true),
    };
    let matches = command.clone().try_get_matches_from(&with.argv)?;
    let cli = C::from_arg_matches(&matches)?;
    let declared =
        crate::parameters::declared_values(&command, &matches, with.subcommand.as_deref());
    Ok((cli, ros, declared))
}

/// [`parse_with_parameters`], then the graph options from defaults, `env`, the ROS arguments
/// (with the declared parameters, read-only but `use_sim_time`) and the flattened
/// [`GraphArgs`] that `graph` picks out of `C`. Returns the ROS arguments too (for
/// `--log-level`).
pub fn parse_node_cli<C, I, S>(
    argv: I,
    default_node_name: &str,
    env: &EnvSettings,
    graph: impl Fn(&C) -> &GraphArgs,
) -> Result<(C, GraphOptions, RosArgs), NodeCliError>
where
    C: clap::Parser,
    I: IntoIterator<Item = S>,
    S: Into<String>,
{
    let (cli, ros, declared) = parse_with_parameters::<C, _, _>(argv, default_node_name)?;
    let opts = graph(&cli).apply(
        GraphOptions::new(default_node_name)
            .with_env(env)
            .with_ros_args(&ros)
            .with_declared(declared),
    );
    Ok((cli, opts, ros))
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Debug, Parser)]
    struct Sim {
        #[command(flatten)]
        graph: GraphArgs,
        #[arg(long, default_value = "lockstep")]
        mode: String,
        #[arg(long, default_value_t = 1)]
        steps: u32,
    }

    fn parse(
        argv: &[&str],
        env: EnvSettings,
    ) -> Result<(Sim, GraphOptions, RosArgs), NodeCliError> {
        parse_node_cli::<Sim, _, _>(argv.iter().copied(), "arena_sim", &env, |c| &c.graph)
    }

    #[test]
    fn launch_file_command_line_resolves_to_one_options_value() {
        let env = EnvSettings {
            domain_id: Some(5),
            ..EnvSettings::default()
        };
        let (cli, opts, ros) = parse(
            &[
                "arena_sim_node",
                "--ros-args",
                "-r",
                "__ns:=/w1",
                "-p",
                "mode:=realtime",
                "-p",
                "use_sim_time:=true",
                "--log-level",
                "debug",
            ],
            env,
        )
        .unwrap();
        assert_eq!(cli.mode, "realtime");
        assert_eq!(opts.domain_id, 5);
        assert_eq!(
            opts.node_name().unwrap().fully_qualified_name(),
            "/w1/arena_sim"
        );
        assert_eq!(
            opts.parameter("mode"),
            Some(&ros2_client::ParameterValue::String("realtime".into()))
        );
        assert_eq!(
            opts.parameter("use_sim_time"),
            Some(&ros2_client::ParameterValue::Boolean(true))
        );
        assert_eq!(opts.read_only, ["mode", "steps"]);
        assert_eq!(ros.log_level.as_deref(), Some("debug"));
    }

    #[test]
    fn options_are_declared_parameters_and_a_written_option_wins() {
        let (cli, opts, _) = parse(
            &[
                "sim",
                "--steps",
                "4",
                "--ros-args",
                "-p",
                "steps:=9",
                "-p",
                "mode:=realtime",
            ],
            EnvSettings::default(),
        )
        .unwrap();
        assert_eq!((cli.mode.as_str(), cli.steps), ("realtime", 4));
        assert_eq!(
            opts.parameters,
            [
                (
                    "mode".to_owned(),
                    ros2_client::ParameterValue::String("realtime".into())
                ),
                ("steps".to_owned(), ros2_client::ParameterValue::Integer(4)),
            ]
        );
        // Defaults are declared too; the graph options are not parameters.
        let (_, opts, _) = parse(&["sim", "--domain-id", "3"], EnvSettings::default()).unwrap();
        assert_eq!(opts.read_only, ["mode", "steps"]);
        assert_eq!(
            opts.parameter("steps"),
            Some(&ros2_client::ParameterValue::Integer(1))
        );
    }

    #[test]
    fn an_undeclared_parameter_is_refused_with_the_declared_names() {
        let err = parse(
            &["sim", "--ros-args", "-r", "__node:=s1", "-p", "bogus:=1"],
            EnvSettings::default(),
        )
        .unwrap_err()
        .to_string();
        assert_eq!(
            err,
            "parameter \"bogus\" is not declared by node s1 (it declares: mode, steps, use_sim_time)"
        );
        for graph_option in ["domain_id", "discovery"] {
            let p = format!("{graph_option}:=1");
            assert!(parse(&["sim", "--ros-args", "-p", &p], EnvSettings::default()).is_err());
        }
        assert!(matches!(
            parse(
                &["sim", "--ros-args", "-p", "steps:=[1, 2]"],
                EnvSettings::default()
            ),
            Err(NodeCliError::Graph(GraphError::BadParameterValue { .. }))
        ));
        // A value the option cannot take is clap's error, as `--steps x` would be.
        assert!(matches!(
            parse(
                &["sim", "--ros-args", "-p", "steps:=x"],
                EnvSettings::default()
            ),
            Err(NodeCliError::Clap(_))
        ));
    }

    #[test]
    fn explicit_options_win_over_the_environment() {
        let env = EnvSettings {
            domain_id: Some(5),
            discovery: Some(DiscoveryRange::Subnet),
            ..EnvSettings::default()
        };
        let (_, opts, _) = parse(
            &[
                "sim",
                "--domain-id",
                "77",
                "--discovery",
                "localhost",
                "--service-mapping",
                "cyclone",
            ],
            env,
        )
        .unwrap();
        assert_eq!(
            (opts.domain_id, opts.discovery, opts.service_mapping),
            (77, DiscoveryRange::Localhost, ServiceMappingKind::Cyclone)
        );
    }

    #[test]
    fn errors_say_which_layer_refused() {
        assert!(matches!(
            parse(&["sim", "--domain-id", "233"], EnvSettings::default()),
            Err(NodeCliError::Clap(_))
        ));
        assert!(matches!(
            parse(&["sim", "--bogus"], EnvSettings::default()),
            Err(NodeCliError::Clap(_))
        ));
        assert!(matches!(
            parse(
                &["sim", "--ros-args", "--params-file", "/no/such.yaml"],
                EnvSettings::default()
            ),
            Err(NodeCliError::Graph(GraphError::ParamsFile { .. }))
        ));
    }
}

/// `--foxglove [HOST:]PORT` and `--foxglove-remote`: the Foxglove live sink of
/// `arena_sim_node` and `evolver_node replay` ([`crate::foxglove`]).
///
/// ```
/// use clap::Parser;
/// use graph_runtime::cli::FoxgloveArgs;
/// #[derive(Parser)]
/// struct Cli {
///     #[command(flatten)]
///     fox: FoxgloveArgs,
/// }
/// let cli = Cli::try_parse_from(["x", "--foxglove", "8765"]).unwrap();
/// assert!(cli.fox.address().unwrap().unwrap().ip().is_loopback());
/// let remote = Cli::try_parse_from(["x", "--foxglove", "0.0.0.0:8765"]).unwrap();
/// assert!(remote.fox.address().is_err());
/// assert!(Cli::try_parse_from(["x"]).unwrap().fox.address().unwrap().is_none());
/// ```
#[cfg(feature = "foxglove")]
#[derive(Debug, Clone, Default, PartialEq, clap::Args)]
pub struct FoxgloveArgs {
    /// Serve the messages to Foxglove (WebSocket, ws://HOST:PORT; cdr channels with ros2msg
    /// schemas, as the bags hold them). HOST defaults to 127.0.0.1; a host that is not a
    /// loopback address is refused unless --foxglove-remote is given too (the server has no
    /// authentication). Port 0 takes a free one (printed). Old clients (Foxglove Studio 1.48)
    /// are served too.
    #[arg(long, value_name = "[HOST:]PORT")]
    pub foxglove: Option<crate::foxglove::FoxgloveAddress>,
    /// With --foxglove: allow a HOST that is not a loopback address (anyone who reaches it
    /// sees the messages).
    #[arg(long, requires = "foxglove")]
    pub foxglove_remote: bool,
}

#[cfg(feature = "foxglove")]
impl FoxgloveArgs {
    /// The address to serve on, if `--foxglove` was given (checked for loopback).
    pub fn address(&self) -> Result<Option<std::net::SocketAddr>, crate::foxglove::FoxgloveError> {
        self.foxglove
            .as_ref()
            .map(|a| a.resolve(self.foxglove_remote))
            .transpose()
    }

    /// Starts the sink if `--foxglove` was given, and says where on stderr; `rate`: how many
    /// times faster than recorded the caller sends (`FoxgloveSink::start_at_rate`).
    pub fn start(
        &self,
        name: &str,
        rate: f64,
    ) -> Result<Option<crate::foxglove::FoxgloveSink>, crate::foxglove::FoxgloveError> {
        let Some(addr) = self.address()? else {
            return Ok(None);
        };
        let sink = crate::foxglove::FoxgloveSink::start_at_rate(addr, name, rate)?;
        eprintln!("foxglove: serving on ws://{}", sink.address());
        Ok(Some(sink))
    }
}
