//! The shipped Kubernetes manifests (`deploy/kubernetes/`): valid against the Kubernetes API
//! schemas (`kubernetes-validate --strict`, which carries them, offline), their pods within the
//! "restricted" Pod Security Standard with a read-only root file system, and consistent with
//! each other (shard count, claim, merge list).
//!
//! Needs `kubernetes-validate` (`pip install kubernetes-validate`, with PyYAML): ignored where
//! `build.rs` finds none, and run (failing without it) under `CI=true`.

use std::process::Command;

use crate::common::root;

const MANIFESTS: [&str; 2] = ["deploy/kubernetes/touchdown-job.yaml", "deploy/kubernetes/touchdown-merge-job.yaml"];

#[cfg_attr(
    not(touchdown_kubeval),
    ignore = "needs kubernetes-validate (pip install kubernetes-validate; CI=true requires it)"
)]
#[test]
fn the_kubernetes_manifests_are_valid_restricted_and_consistent() {
    let paths: Vec<_> = MANIFESTS.iter().map(|m| root().join(m)).collect();
    let o =
        Command::new("kubernetes-validate").arg("--strict").args(&paths).output().expect("kubernetes-validate runs");
    assert!(o.status.success(), "{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));

    // The restricted profile (kubernetes.io/docs/concepts/security/pod-security-standards), as
    // the checks a "restricted" namespace's admission makes on each pod, and the cross-file
    // facts that keep the shards and the merge in step.
    let script = r#"
import sys, yaml
docs = [d for p in sys.argv[1:] for d in yaml.safe_load_all(open(p)) if d]
jobs = {d["metadata"]["name"]: d for d in docs if d["kind"] == "Job"}
claims = {d["metadata"]["name"] for d in docs if d["kind"] == "PersistentVolumeClaim"}
for name, job in jobs.items():
    pod = job["spec"]["template"]["spec"]
    psc = pod.get("securityContext", {})
    assert psc.get("runAsNonRoot") is True, (name, "runAsNonRoot")
    assert psc.get("runAsUser", 1) != 0, (name, "runAsUser 0")
    assert psc.get("seccompProfile", {}).get("type") in ("RuntimeDefault", "Localhost"), (name, "seccomp")
    for v in pod.get("volumes", []):
        assert set(v) - {"name"} <= {"persistentVolumeClaim", "emptyDir", "configMap", "secret", "projected"}, (name, v)
        if "persistentVolumeClaim" in v:
            assert v["persistentVolumeClaim"]["claimName"] in claims, (name, "claim not defined")
    for c in pod["containers"]:
        sc = c.get("securityContext", {})
        assert sc.get("allowPrivilegeEscalation") is False, (name, "allowPrivilegeEscalation")
        assert sc.get("readOnlyRootFilesystem") is True, (name, "readOnlyRootFilesystem")
        assert "ALL" in sc.get("capabilities", {}).get("drop", []), (name, "capabilities")
        assert not sc.get("privileged", False), (name, "privileged")
        r = c.get("resources", {})
        assert r.get("requests") and r.get("limits"), (name, "requests and limits")
        mounts = {m["mountPath"] for m in c.get("volumeMounts", [])}
        assert "/tmp" in mounts, (name, "a writable /tmp")
run = jobs["touchdown-naca1154-monte-carlo"]
n = run["spec"]["completions"]
env = {e["name"]: e["value"] for e in run["spec"]["template"]["spec"]["containers"][0]["env"]}
assert env["TOUCHDOWN_SHARD_COUNT"] == str(n), "TOUCHDOWN_SHARD_COUNT != completions"
merge = jobs["touchdown-naca1154-monte-carlo-merge"]["spec"]["template"]["spec"]["containers"][0]["command"]
shards = [a for a in merge if "/shard-" in a]
assert shards == [f"/results/naca1154-monte-carlo/shard-{k}-of-{n}" for k in range(1, n + 1)], shards
print("ok", len(jobs), "jobs")
"#;
    let o = Command::new("python3").arg("-c").arg(script).args(&paths).output().expect("python3 runs");
    assert!(o.status.success(), "{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert_eq!(String::from_utf8_lossy(&o.stdout).trim(), "ok 2 jobs");
}
