//! `naff titan integrate` on a short span: files, manifest, exit codes.

/// `naff titan integrate` on a short span: files, manifest, exit codes.
#[test]
fn cli_integrate_writes_the_output_directory() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let status = crate::util::naff_command()
        .args([
            "titan",
            "integrate",
            "--ephemeris",
            "circular",
            "--years",
            "1",
        ])
        .args(["--decimations", "848,864", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["steps"], 6250);
    assert_eq!(manifest["ephemeris"], "circular");
    let text = std::fs::read_to_string(out.join("samples_848.csv")).unwrap();
    assert_eq!(
        text.lines().next().unwrap(),
        "t,P,R,p,r,xi_q,eta_q,sigma,rho,K,J,I6"
    );
    assert_eq!(text.lines().count(), 1 + 6250 / 848 + 1);

    for (args, code) in [
        (vec!["--ephemeris", "nowhere"], 2),
        (vec!["--decimations", "848,3"], 2),
        (vec!["--ephemeris", "tass:/nonexistent/dir"], 1),
    ] {
        let o = crate::util::naff_command()
            .args(["titan", "integrate", "--years", "1", "--quiet", "--out"])
            .arg(dir.path().join("bad"))
            .args(&args)
            .output()
            .unwrap();
        assert_eq!(
            o.status.code(),
            Some(code),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(stderr.lines().count(), 1, "one-line error: {stderr}");
    }
}
