//! `stablegrasp serve`: the browser explorer, a local web server (see `stablegrasp::serve`).

use std::net::IpAddr;

use anyhow::Context as _;
use clap::Args;
use stablegrasp::serve::{DEFAULT_HOST, DEFAULT_PORT, run as serve};

/// Serve the explorer page and its API until interrupted.
#[derive(Args, Debug)]
pub struct ServeArgs {
    /// Port to listen on (0: any free port; the URL printed names it).
    #[arg(long, default_value_t = DEFAULT_PORT)]
    port: u16,
    /// Address to listen on; the default, the loopback address, keeps the server private to
    /// this machine.
    #[arg(long, default_value_t = DEFAULT_HOST)]
    host: IpAddr,
    /// Open the page in the default browser.
    #[arg(long)]
    open: bool,
}

/// Run the command.
pub fn run(args: &ServeArgs) -> anyhow::Result<()> {
    serve(args.host, args.port, |url| {
        println!("stablegrasp explorer: {url}  (Ctrl-C stops it)");
        if args.open && webbrowser::open(url).is_err() {
            super::note(&format!("cannot open a browser: open {url} yourself"));
        }
    })
    .with_context(|| format!("cannot serve on {}:{}", args.host, args.port))
}
