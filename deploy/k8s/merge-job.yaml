# The merge, once strahl-render has completed (deploy/k8s/run.sh waits for it): every
# /work/part-*.part into /work/image.exr, with its statistics.
apiVersion: batch/v1
kind: Job
metadata:
  name: strahl-merge
spec:
  backoffLimit: 1
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: strahl:0.1.0
          command: ["sh", "-c"]
          args:
            - strahl merge /work/part-*.part --out /work/image.exr --stats /work/merge.json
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
            claimName: strahl-work
