# The summary after uvd-batch-job.yaml completed: /data/out/index.json and index.csv.
apiVersion: batch/v1
kind: Job
metadata:
  name: uvd-batch-summary
spec:
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: uvd-batch-summary
          image: uvd:0.1
          command: ["uvd", "batch", "summary", "--out", "/data/out", "--manifest",
                    "/data/manifest.tsv"]
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: uvd-data
