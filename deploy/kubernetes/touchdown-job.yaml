# A touchdown campaign as a Kubernetes Indexed Job: pod K (JOB_COMPLETION_INDEX, from 0) runs
# shard K+1 of TOUCHDOWN_SHARD_COUNT into /results/<campaign>/shard-(K+1)-of-N/ on the shared
# volume claimed below. Kubernetes does not tell a pod the completion count, so
# TOUCHDOWN_SHARD_COUNT must be set to the same value as `completions` (change both together).
#
#   kubectl apply -f deploy/kubernetes/touchdown-job.yaml
#   kubectl wait --for=condition=complete job/touchdown-naca1154-monte-carlo --timeout=24h
#   kubectl apply -f deploy/kubernetes/touchdown-merge-job.yaml     # merges the shards
#
# A pod that is restarted (OnFailure, an evicted node) resumes from the last batch it completed:
# its checkpoint lives in its shard's folder on the volume. The pods meet the "restricted" Pod
# Security Standard (non-root, no privilege escalation, no capabilities, the runtime's seccomp
# profile) with a read-only root file system: touchdown writes only to the volume and /tmp.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: touchdown-results
spec:
  # Every pod writes its own shard folder and the merge reads them all: one volume that many
  # nodes mount read-write. Set storageClassName to a class that offers ReadWriteMany (NFS,
  # CephFS, EFS, Filestore, ...).
  accessModes: [ReadWriteMany]
  resources:
    requests:
      storage: 20Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: touchdown-naca1154-monte-carlo
spec:
  completionMode: Indexed
  completions: 4            # the shard count: keep TOUCHDOWN_SHARD_COUNT below equal to it
  parallelism: 4
  backoffLimit: 8
  template:
    spec:
      restartPolicy: OnFailure
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001        # the volume's files belong to the pods' group
        seccompProfile: { type: RuntimeDefault }
      containers:
        - name: touchdown
          # The image of the repository's Dockerfile (the touchdown binary on the PATH, the
          # campaigns/ folder in /opt/touchdown, user 10001), pushed to your registry.
          image: registry.example.com/touchdown:0.1.0
          workingDir: /opt/touchdown
          command: ["touchdown", "run", "campaigns/naca1154-monte-carlo.toml",
                    "--out", "/results/naca1154-monte-carlo", "--device", "cpu"]
          env:
            - name: TOUCHDOWN_SHARD_COUNT
              value: "4"    # = spec.completions
            - name: RAYON_NUM_THREADS
              value: "4"    # = the CPU request
            - name: TMPDIR
              value: /tmp
            - name: XDG_RUNTIME_DIR
              value: /tmp
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: { drop: [ALL] }
          resources:
            # The memory is that of the batches in flight, not of the campaign (10 million
            # cases of the quick start took 810 MB on the CPU path).
            requests: { cpu: "4", memory: 2Gi }
            limits: { cpu: "4", memory: 2Gi }
          volumeMounts:
            - name: results
              mountPath: /results
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: touchdown-results
        - name: tmp
          emptyDir: { sizeLimit: 1Gi }
