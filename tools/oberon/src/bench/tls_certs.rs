//! The `tls` bench transport's throwaway certificates: a CA and a hub
//! certificate for 127.0.0.1, made with the `openssl` command line tool in
//! a temporary directory removed when the run ends.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::Context;

#[derive(Debug)]
pub struct ThrowawayCerts {
    dir: PathBuf,
    pub ca: PathBuf,
    pub cert: PathBuf,
    pub key: PathBuf,
}

fn openssl(dir: &Path, args: &[&str]) -> anyhow::Result<()> {
    let out = Command::new("openssl")
        .current_dir(dir)
        .args(args)
        .output()
        .context(
            "the tls transport makes a throwaway certificate with the openssl command line \
             tool, which did not run",
        )?;
    anyhow::ensure!(
        out.status.success(),
        "openssl {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&out.stderr).trim()
    );
    Ok(())
}

impl ThrowawayCerts {
    pub fn make() -> anyhow::Result<ThrowawayCerts> {
        let dir = std::env::temp_dir().join(format!("oberon-bench-tls-{}", std::process::id()));
        std::fs::create_dir_all(&dir)
            .with_context(|| format!("cannot create {}", dir.display()))?;
        let ec = [
            "-newkey",
            "ec",
            "-pkeyopt",
            "ec_paramgen_curve:prime256v1",
            "-nodes",
        ];
        let certs = ThrowawayCerts {
            ca: dir.join("ca.pem"),
            cert: dir.join("hub.pem"),
            key: dir.join("hub.key"),
            dir,
        };
        let d = &certs.dir;
        openssl(
            d,
            &[
                &["req", "-x509"][..],
                &ec,
                &[
                    "-keyout",
                    "ca.key",
                    "-out",
                    "ca.pem",
                    "-days",
                    "1",
                    "-subj",
                    "/CN=oberon-bench-ca",
                ],
            ]
            .concat(),
        )?;
        openssl(
            d,
            &[
                &["req"][..],
                &ec,
                &[
                    "-keyout",
                    "hub.key",
                    "-out",
                    "hub.csr",
                    "-subj",
                    "/CN=oberon-bench-hub",
                ],
            ]
            .concat(),
        )?;
        std::fs::write(
            d.join("hub.ext"),
            "subjectAltName=IP:127.0.0.1\nbasicConstraints=CA:FALSE\nextendedKeyUsage=serverAuth\n",
        )
        .context("cannot write the certificate extensions")?;
        openssl(
            d,
            &[
                "x509",
                "-req",
                "-in",
                "hub.csr",
                "-CA",
                "ca.pem",
                "-CAkey",
                "ca.key",
                "-set_serial",
                "2",
                "-out",
                "hub.pem",
                "-days",
                "1",
                "-extfile",
                "hub.ext",
            ],
        )?;
        Ok(certs)
    }
}

impl Drop for ThrowawayCerts {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}
