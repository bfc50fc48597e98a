#![deny(unsafe_code)]

use clap::{Parser, Subcommand};

/// Large blocks (the node arrays) on cache lines ([`hfdem::allocator`]).
#[global_allocator]
static ALLOCATOR: hfdem::allocator::LineAligned = hfdem::allocator::LineAligned;

/// hfdem: hybrid finite-discrete element simulation of brittle fracture.
#[derive(Debug, Parser)]
#[command(version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Direct tension run on a scene (default: the paper's specimen, Case 1).
    Run(hfdem::run_command::RunArgs),
    /// Time the explicit loop on this machine (ns per tet-step).
    Bench(hfdem::bench_command::BenchArgs),
    /// Monte Carlo statistics of the Eq. (8) facet strengths (Figures 2 and 5).
    Strengths(hfdem::strengths_command::StrengthsArgs),
    /// Build or import a tetrahedral mesh and report its Table 2 statistics.
    Mesh(hfdem::mesh_command::MeshArgs),
    /// The paper's studies (mesh, weibull), speed against error (pareto), intrinsic against extrinsic insertion (insertion), merge of shards.
    Study(Box<hfdem::study_command::StudyArgs>),
}

fn main() -> std::process::ExitCode {
    match run(Cli::parse()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            // Our errors carry their context in their own message.
            eprintln!("error: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Run(args) => hfdem::run_command::execute(&args)?,
        Command::Bench(args) => hfdem::bench_command::run(&args)?,
        Command::Strengths(args) => hfdem::strengths_command::run(&args)?,
        Command::Mesh(args) => hfdem::mesh_command::run(&args)?,
        Command::Study(args) => hfdem::study_command::run(&args)?,
    }
    Ok(())
}
