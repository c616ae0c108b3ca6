//! `axisym serve`: the explorer (`axisym_server`) on a local port.
//!
//! Prints `listening on URL` on standard output once the socket is bound
//! (the bound address: with `--port 0`, the port the system chose), then
//! serves until the process is ended. The URL is `http://127.0.0.1:PORT`
//! on loopback, and carries the token of this start (`/?token=…`) when the
//! token is required: off loopback (which needs `--allow-remote`, and
//! warns on standard error) or with `--require-token`.

use anyhow::{bail, Context, Result};
use axisym_server::{Access, Explorer, Robot, Token};
use std::io::Write;
use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::process::ExitCode;

/// `axisym serve`'s options.
#[derive(clap::Args)]
pub struct Args {
    /// A preset name (see `axisym presets`) or the path of a robot file.
    #[arg(short, long, value_name = "R", default_value = "tau-triangular")]
    robot: String,
    /// The port; 0 lets the system choose a free one (printed).
    #[arg(
        long,
        value_name = "P",
        default_value_t = 8080,
        allow_hyphen_values = true
    )]
    port: u16,
    /// The address to listen on. The default answers this machine only;
    /// any other (e.g. 0.0.0.0) needs --allow-remote, and then the token
    /// on every API request.
    #[arg(long, value_name = "ADDR", default_value_t = IpAddr::V4(Ipv4Addr::LOCALHOST))]
    bind: IpAddr,
    /// Listen off loopback (--bind): everyone who can reach the address and
    /// has the printed URL (its token) can read and replace the robot.
    #[arg(long)]
    allow_remote: bool,
    /// Answer this host name too (e.g. the machine's name, or a proxy's);
    /// repeatable. Others than localhost, 127.0.0.1, [::1] and the bound
    /// address get a 403.
    #[arg(long, value_name = "NAME")]
    allow_host: Vec<String>,
    /// Require the token on loopback too (off loopback it always is).
    #[arg(long)]
    require_token: bool,
    /// Open the page in the default browser.
    #[arg(long)]
    open: bool,
}

/// The robot, resolved as every command resolves `--robot` (the same
/// messages), with its file's text when it is a file.
fn load(r: &str) -> Result<Robot> {
    let m = crate::robot::resolve(r)?;
    if axisym::presets::spec(r).is_some() {
        return Ok(Robot::from_manipulator(m));
    }
    let text =
        std::fs::read_to_string(r).with_context(|| format!("cannot read robot file `{r}`"))?;
    Ok(Robot::new(m, text))
}

/// Opens `url` with the desktop's opener; a failure is only reported.
fn open(url: &str) {
    let opener = if cfg!(target_os = "macos") {
        "open"
    } else if cfg!(windows) {
        "explorer"
    } else {
        "xdg-open"
    };
    if let Err(e) = std::process::Command::new(opener).arg(url).spawn() {
        let _ = writeln!(
            std::io::stderr(),
            "cannot open a browser ({opener}: {e}); open {url}"
        );
    }
}

/// The warning of a server off loopback, on standard error.
fn warn_remote(address: SocketAddr, url: &str) {
    let _ = writeln!(
        std::io::stderr(),
        "WARNING: axisym serve listens on {address}, not on loopback: everyone who can \
         reach it and has the token can read and replace the robot. The token travels \
         in clear text (plain HTTP): use this only on a network you trust, or behind a \
         TLS proxy or an SSH tunnel. Open {url} (from another machine, with this \
         machine's address; a host name needs --allow-host NAME)."
    );
}

/// Runs the server until the process is ended.
pub fn run(args: &Args) -> Result<ExitCode> {
    if !args.bind.is_loopback() && !args.allow_remote {
        bail!(
            "--bind {} is not a loopback address: everyone who can reach it could read and \
             replace the robot. Add --allow-remote to listen there anyway (every API request \
             then needs the printed token)",
            args.bind
        );
    }
    let robot = load(&args.robot)?;
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .context("cannot start the server's runtime")?;
    runtime.block_on(async {
        let wanted = SocketAddr::new(args.bind, args.port);
        let listener = tokio::net::TcpListener::bind(wanted)
            .await
            .with_context(|| format!("cannot listen on {wanted}"))?;
        let address = listener.local_addr().context("the bound address")?;
        let token = Token::random().context("no random token: the system has no random source")?;
        let mut access = Access::new(address, token).require_token(args.require_token);
        for name in &args.allow_host {
            access = access.allow_host(name).context("--allow-host")?;
        }
        let url = access.url();
        if !address.ip().is_loopback() {
            warn_remote(address, &url);
        }
        let server = tokio::spawn(axisym_server::serve(listener, Explorer::new(robot), access));
        let mut out = std::io::stdout().lock();
        writeln!(out, "listening on {url}")?;
        out.flush()?;
        drop(out);
        if args.open {
            open(&url);
        }
        server
            .await
            .context("the server stopped")?
            .context("the server stopped")?;
        Ok(ExitCode::SUCCESS)
    })
}
