//! Every flag and positional of every `oberon` command has help text:
//! walks clap's command tree (issue 19 item 6).

use clap::CommandFactory;

use crate::Cli;

/// Commands whose files another task owns this session (`bench`: the
/// hub-performance work); their missing help is listed to it instead.
const ELSEWHERE: &[&str] = &["oberon bench"];

/// `path: --flag` of every visible argument without help, in tree order.
fn missing_help(cmd: &clap::Command, path: &str, out: &mut Vec<String>) {
    for arg in cmd.get_arguments() {
        let id = arg.get_id().as_str();
        if arg.is_hide_set() || id == "help" || id == "version" {
            continue;
        }
        if arg.get_help().is_none() && arg.get_long_help().is_none() {
            let name = match arg.get_long() {
                Some(long) => format!("--{long}"),
                None => format!("<{id}>"),
            };
            out.push(format!("{path}: {name}"));
        }
    }
    for sub in cmd.get_subcommands() {
        let sub_path = format!("{path} {}", sub.get_name());
        if !sub.is_hide_set() && !ELSEWHERE.contains(&sub_path.as_str()) {
            missing_help(sub, &sub_path, out);
        }
    }
}

#[test]
fn every_argument_has_help() {
    let mut cmd = Cli::command();
    cmd.build();
    let mut missing = Vec::new();
    missing_help(&cmd, "oberon", &mut missing);
    assert!(missing.is_empty(), "no help text:\n{}", missing.join("\n"));
}

#[test]
fn the_walk_sees_arguments_without_help() {
    let cmd = clap::Command::new("t")
        .arg(clap::Arg::new("quiet").long("quiet"))
        .subcommand(clap::Command::new("s").arg(clap::Arg::new("file")));
    let mut missing = Vec::new();
    missing_help(&cmd, "t", &mut missing);
    assert_eq!(missing, ["t: --quiet", "t s: <file>"]);
}
