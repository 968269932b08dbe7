//! The shipped URDFs pass urdfdom's reference parser `check_urdf` (Debian liburdfdom-tools),
//! the parser ROS uses. CI installs it; elsewhere the test says how to get it.

use std::path::Path;
use std::process::Command;

#[test]
fn shipped_urdfs_pass_check_urdf() {
    if Command::new("check_urdf").output().is_err() {
        assert!(
            std::env::var_os("CI").is_none(),
            "check_urdf is missing in CI: .ci/run must install liburdfdom-tools"
        );
        eprintln!(
            "check_urdf not installed (apt-get install liburdfdom-tools); skipped outside CI"
        );
        return;
    }
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/vehicles");
    for name in ["pre", "mid", "post"] {
        let path = dir.join(format!("{name}.urdf"));
        let out = Command::new("check_urdf").arg(&path).output().unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success() && text.contains("Successfully Parsed XML"),
            "{}: {text}{}",
            path.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        // Hull with four track modules.
        assert!(text.contains("root Link: hull has 4 child(ren)"), "{text}");
        for link in ["track_fl", "track_fr", "track_rl", "track_rr"] {
            assert!(
                text.contains(link),
                "{name}.urdf has no {link} link: {text}"
            );
        }
    }
}
