//! All of the launcher's unsafe code: the parent-death signal installed
//! between fork and exec, and kill(2) of a child's process group. Each is one small function.

use std::io;

/// Makes the kernel SIGKILL this (forked, not yet exec'd) child when the
/// launcher dies, even by SIGKILL, so that no child outlives it. Runs in
/// the child between fork and exec (`pre_exec`). `launcher` is the
/// launcher's pid read before the fork: if it already died, the child is
/// orphaned and exits at once instead of running unsupervised.
#[allow(unsafe_code)]
fn die_with_parent(launcher: libc::pid_t) -> io::Result<()> {
    // SAFETY: prctl(PR_SET_PDEATHSIG) and getppid are async-signal-safe
    // system calls with no memory arguments; nothing here allocates or
    // takes a lock, as code between fork and exec must not.
    unsafe {
        if libc::prctl(
            libc::PR_SET_PDEATHSIG,
            libc::SIGKILL as libc::c_ulong,
            0,
            0,
            0,
        ) != 0
        {
            return Err(io::Error::last_os_error());
        }
        if libc::getppid() != launcher {
            libc::_exit(1);
        }
    }
    Ok(())
}

/// Sends `signal` to the process group of the child `pid` (each child
/// leads a group of its own), so that what a program started (a script's
/// interpreter, a shell's commands) stops with it.
#[allow(unsafe_code)]
pub fn signal_group(pid: u32, signal: libc::c_int) -> io::Result<()> {
    let pid = libc::pid_t::try_from(pid)
        .map_err(|_| io::Error::new(io::ErrorKind::InvalidInput, "pid out of range"))?;
    // SAFETY: kill(2) takes plain integers and touches no memory of ours.
    if unsafe { libc::kill(-pid, signal) } != 0 {
        return Err(io::Error::last_os_error());
    }
    Ok(())
}

/// Arranges for the child `cmd` will start to run `die_with_parent`
/// between fork and exec.
#[allow(unsafe_code)]
pub fn die_with_launcher(cmd: &mut tokio::process::Command) {
    let launcher = libc::pid_t::try_from(std::process::id()).unwrap_or(libc::pid_t::MAX);
    // SAFETY: the closure runs between fork and exec and only calls
    // `die_with_parent`, which makes async-signal-safe system calls and
    // neither allocates nor locks.
    unsafe {
        cmd.pre_exec(move || die_with_parent(launcher));
    }
}

/// "SIGKILL" for 9, and so on, for exit reports.
pub fn signal_name(signal: i32) -> String {
    match signal {
        libc::SIGHUP => "SIGHUP".into(),
        libc::SIGINT => "SIGINT".into(),
        libc::SIGQUIT => "SIGQUIT".into(),
        libc::SIGABRT => "SIGABRT".into(),
        libc::SIGKILL => "SIGKILL".into(),
        libc::SIGSEGV => "SIGSEGV".into(),
        libc::SIGPIPE => "SIGPIPE".into(),
        libc::SIGTERM => "SIGTERM".into(),
        n => format!("signal {n}"),
    }
}
