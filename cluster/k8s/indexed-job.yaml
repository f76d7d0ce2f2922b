# A ptolife plan's shards as a Kubernetes Indexed Job: pod K runs shard K of the plan
# (JOB_COMPLETION_INDEX, set by Kubernetes ≥ 1.24) into /work/shards/shard-K on a shared volume.
# Set `completions`, `parallelism` and PTOLIFE_SHARD_COUNT together: completions is the shard
# count (`ptolife plan PIPELINE --shards N` shows the balance), parallelism how many pods run at
# once. Then apply merge-job.yaml once every index has succeeded:
#
#   kubectl apply -f indexed-job.yaml
#   kubectl wait --for=condition=complete job/ptolife-shards --timeout=24h
#   kubectl apply -f merge-job.yaml
#
# The image holds the `ptolife` binary; the volume `ptolife-work` (a ReadWriteMany claim: NFS,
# CephFS, an object-store mount) holds the pipeline file at /work/pipeline.yaml and receives
# the shards. A failed index is retried by the Job (backoffLimitPerIndex); its pod resumes, so
# the cases it had vouched for are not run again.
apiVersion: batch/v1
kind: Job
metadata:
  name: ptolife-shards
  labels:
    app.kubernetes.io/name: ptolife
    app.kubernetes.io/component: shard
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimitPerIndex: 2
  maxFailedIndexes: 8
  template:
    metadata:
      labels:
        app.kubernetes.io/name: ptolife
        app.kubernetes.io/component: shard
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: registry.example.com/ptolife:0.2.0
          command: ["/bin/sh", "-c"]
          args:
            - >-
              exec ptolife run /work/pipeline.yaml --shard-from-env --resume
              --out /work/shards/shard-${JOB_COMPLETION_INDEX} --threads 2
          env:
            - name: PTOLIFE_SHARD_COUNT
              value: "8"
          resources:
            requests:
              cpu: "2"
              memory: 2Gi
            limits:
              cpu: "2"
              memory: 4Gi
          volumeMounts:
            - name: work
              mountPath: /work
      volumes:
        - name: work
          persistentVolumeClaim:
            claimName: ptolife-work
