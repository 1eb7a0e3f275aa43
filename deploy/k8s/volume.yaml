# The shared folder the parts are written to and the merge reads: a volume every render pod
# mounts (ReadWriteMany, e.g. NFS or CephFS; on a one-node cluster ReadWriteOnce will do).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: strahl-work
spec:
  accessModes: ["ReadWriteMany"]
  resources:
    requests:
      storage: 4Gi
