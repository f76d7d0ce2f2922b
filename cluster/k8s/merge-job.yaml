# The merge of the shards that indexed-job.yaml wrote: one pod, `ptolife merge` over every
# /work/shards/shard-* into /work/merged. It exits 2 and writes nothing when the shards do not
# cover the plan exactly once; its log names the cases and the indices to rerun.
apiVersion: batch/v1
kind: Job
metadata:
  name: ptolife-merge
  labels:
    app.kubernetes.io/name: ptolife
    app.kubernetes.io/component: merge
spec:
  completions: 1
  parallelism: 1
  backoffLimit: 0
  template:
    metadata:
      labels:
        app.kubernetes.io/name: ptolife
        app.kubernetes.io/component: merge
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: registry.example.com/ptolife:0.2.0
          command: ["/bin/sh", "-c"]
          args:
            - exec ptolife merge /work/shards/shard-* --out /work/merged
          resources:
            requests:
              cpu: "1"
              memory: 2Gi
          volumeMounts:
            - name: work
              mountPath: /work
      volumes:
        - name: work
          persistentVolumeClaim:
            claimName: ptolife-work
