# The parts of one strahl render as a Kubernetes Indexed Job: pod K renders part K of 16
# (JOB_COMPLETION_INDEX, which the Job controller sets for each index) into
# /work/part-K.part on the shared volume. Change `completions` and the N of `--part` together
# (deploy/k8s/check.py checks that they agree); `parallelism` is how many run at once.
apiVersion: batch/v1
kind: Job
metadata:
  name: strahl-render
spec:
  completionMode: Indexed
  completions: 16
  parallelism: 16
  backoffLimitPerIndex: 2
  maxFailedIndexes: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: part
          image: strahl:0.1.0
          command: ["sh", "-c"]
          args:
            - >-
              strahl render --pipeline distributed --spp 4096 --width 3840 --height 2160
              --threads 1 --part "$JOB_COMPLETION_INDEX/16" --out "/work/part-$JOB_COMPLETION_INDEX.part"
          resources:
            requests:
              cpu: "1"
              memory: 1500Mi
            limits:
              memory: 2Gi
          volumeMounts:
            - name: work
              mountPath: /work
      volumes:
        - name: work
          persistentVolumeClaim:
            claimName: strahl-work
