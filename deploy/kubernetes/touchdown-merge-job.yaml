# Merges the shards of deploy/kubernetes/touchdown-job.yaml into
# /results/naca1154-monte-carlo/merged, once that Job is complete:
#
#   kubectl wait --for=condition=complete job/touchdown-naca1154-monte-carlo --timeout=24h
#   kubectl apply -f deploy/kubernetes/touchdown-merge-job.yaml
#
# Kubernetes has no dependency between Jobs, hence the wait. The merge refuses unless every
# shard listed is complete, and a merge run again over a finished result refuses and changes
# nothing. List one folder per completion of the campaign's Job.
apiVersion: batch/v1
kind: Job
metadata:
  name: touchdown-naca1154-monte-carlo-merge
spec:
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile: { type: RuntimeDefault }
      containers:
        - name: merge
          image: registry.example.com/touchdown:0.1.0   # the Dockerfile's image, as the Job's
          command: ["touchdown", "merge",
                    "/results/naca1154-monte-carlo/shard-1-of-4",
                    "/results/naca1154-monte-carlo/shard-2-of-4",
                    "/results/naca1154-monte-carlo/shard-3-of-4",
                    "/results/naca1154-monte-carlo/shard-4-of-4",
                    "--out", "/results/naca1154-monte-carlo/merged"]
          env:
            - name: TMPDIR
              value: /tmp
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities: { drop: [ALL] }
          resources:
            requests: { cpu: "1", memory: 2Gi }
            limits: { cpu: "1", memory: 2Gi }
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
