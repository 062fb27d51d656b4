# Converts an asset library with a Kubernetes Indexed Job: 32 pods, each one shard, as
# slurm-array.sh does with a Slurm job array (which tests/tools/slurm_array_test.sh runs).
# JOB_COMPLETION_INDEX runs 0..31; --shard counts from 1, and pod K-1 writes report-K.json for
# shard K/32, the names the Slurm tasks use. curvify does not create the report's folder.
apiVersion: batch/v1
kind: Job
metadata:
  name: curvify-convert
spec:
  completions: 32
  parallelism: 8
  completionMode: Indexed
  backoffLimit: 4
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: curvify
          image: registry.example.com/curvify:0.1.0
          command: ["/bin/sh", "-c"]
          args:
            - >-
              mkdir -p /data/reports &&
              curvify --inputs-from /data/inputs.txt
              --shard $((JOB_COMPLETION_INDEX + 1))/32
              -o /data/converted --geometry hyperbolic --jobs 4
              --report /data/reports/report-$((JOB_COMPLETION_INDEX + 1)).json
          resources:
            requests: {cpu: "4", memory: 8Gi}
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: asset-library}
