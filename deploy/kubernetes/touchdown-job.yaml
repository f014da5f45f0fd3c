# A touchdown campaign as a Kubernetes Indexed Job: pod K (JOB_COMPLETION_INDEX, from 0) runs
# shard K+1 of TOUCHDOWN_SHARD_COUNT into /results/<campaign>/shard-(K+1)-of-N/ on a shared
# volume. Kubernetes does not tell a pod the completion count, so TOUCHDOWN_SHARD_COUNT must be
# set to the same value as `completions` (change both together).
#
#   kubectl apply -f deploy/kubernetes/touchdown-job.yaml
#   kubectl wait --for=condition=complete job/touchdown-naca1154-monte-carlo --timeout=24h
#   then, in a pod that mounts the same volume:
#   touchdown merge /results/naca1154-monte-carlo/shard-*-of-4 --out /results/naca1154-monte-carlo/merged
#
# A pod that is restarted (OnFailure, an evicted node) resumes from the last batch it completed:
# its checkpoint lives in its shard's folder on the volume.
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
      containers:
        - name: touchdown
          # An image holding the touchdown binary (on the PATH) and the campaigns/ folder.
          image: registry.example.com/touchdown:0.1.0
          workingDir: /opt/touchdown
          command: ["touchdown", "run", "campaigns/naca1154-monte-carlo.toml",
                    "--out", "/results/naca1154-monte-carlo", "--device", "cpu"]
          env:
            - name: TOUCHDOWN_SHARD_COUNT
              value: "4"    # = spec.completions
            - name: RAYON_NUM_THREADS
              value: "4"    # = the CPU request
          resources:
            requests: { cpu: "4", memory: 2Gi }
            limits: { cpu: "4", memory: 2Gi }
          volumeMounts:
            - name: results
              mountPath: /results
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: touchdown-results    # ReadWriteMany: every pod writes its own shard folder
