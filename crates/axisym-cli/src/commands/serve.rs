//! `axisym serve`: the explorer (`axisym_server`) on a local port.
//!
//! Prints `listening on http://ADDR:PORT` (the bound address: with
//! `--port 0`, the port the system chose) on standard output once the
//! socket is bound, then serves until the process is ended.

use anyhow::{Context, Result};
use axisym_server::{Explorer, Robot};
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
    /// any other (e.g. 0.0.0.0) lets everyone who can reach it read and
    /// replace the robot.
    #[arg(long, value_name = "ADDR", default_value_t = IpAddr::V4(Ipv4Addr::LOCALHOST))]
    bind: IpAddr,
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

/// Runs the server until the process is ended.
pub fn run(args: &Args) -> Result<ExitCode> {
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
        let server = tokio::spawn(axisym_server::serve(listener, Explorer::new(robot)));
        let url = format!("http://{address}");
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
