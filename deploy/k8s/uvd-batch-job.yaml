# `uvd batch run` as a Kubernetes Indexed Job: one pod per shard, shard I/N from
# JOB_COMPLETION_INDEX and SHARDS (keep SHARDS equal to completions), every pod writing into the
# same --out on a shared volume (a ReadWriteMany claim named uvd-data holding the dataset and
# /data/manifest.tsv). A pod that fails or is preempted is retried; finished episodes are
# skipped. When the Job completes, apply uvd-batch-summary.yaml:
#   kubectl apply -f deploy/k8s/uvd-batch-job.yaml
#   kubectl wait --for=condition=complete --timeout=24h job/uvd-batch
#   kubectl apply -f deploy/k8s/uvd-batch-summary.yaml
apiVersion: batch/v1
kind: Job
metadata:
  name: uvd-batch
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimit: 8
  template:
    spec:
      restartPolicy: OnFailure
      containers:
        - name: uvd-batch
          image: uvd:0.1
          env:
            - name: SHARDS
              value: "4"
            - name: UVD_BATCH_ARGS
              value: ""
          command: ["/bin/sh", "-c"]
          args:
            - >-
              exec uvd batch run --quiet --manifest /data/manifest.tsv --out /data/out
              --shard "$JOB_COMPLETION_INDEX/$SHARDS" $UVD_BATCH_ARGS
          resources:
            requests:
              cpu: "2"
              memory: 4Gi
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: uvd-data
