# A marsnet Monte Carlo as a Kubernetes Indexed Job: pod i (0-based) runs shard i+1 of 16 into
# the shared volume; merge afterwards with
#   marsnet merge /runs/mc/shard-*-of-16 --out /runs/mc/merged
apiVersion: batch/v1
kind: Job
metadata: {name: marsnet-mc}
spec:
  completions: 16
  parallelism: 16
  completionMode: Indexed
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: mc
          image: your-registry/marsnet:latest
          command: ["sh", "-c"]
          args: ["marsnet -q target mc --trials 100000 --seed 7 --shard $((JOB_COMPLETION_INDEX+1))/16 --out /runs/mc/shard-$((JOB_COMPLETION_INDEX+1))-of-16"]
          volumeMounts: [{name: runs, mountPath: /runs}]
      volumes: [{name: runs, persistentVolumeClaim: {claimName: marsnet-runs}}]
