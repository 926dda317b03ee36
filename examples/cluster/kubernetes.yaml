# Sharded planfig run as a Kubernetes Indexed Job: `completions` pods, each with its
# JOB_COMPLETION_INDEX, write one shard folder to a shared volume. The merge step
# (kubernetes-merge.yaml) runs once the shards' Job has completed:
#
#   kubectl apply -f examples/cluster/kubernetes.yaml
#   kubectl wait --for=condition=complete job/planfig-shards --timeout=2h
#   kubectl apply -f examples/cluster/kubernetes-merge.yaml
#
# The image is any image with the planfig binary and the scenes (e.g. built from this
# repository: `cargo build --release`, copy target/release/planfig and scenes/).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: planfig-results
spec:
  accessModes: [ReadWriteMany]
  resources:
    requests:
      storage: 5Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: planfig-shards
  labels: { step: shards }
spec:
  completionMode: Indexed
  completions: 8          # the shard count: keep it equal to --shard-count below
  parallelism: 8
  backoffLimitPerIndex: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: planfig
          image: ghcr.io/example/planfig:latest
          command: ["/bin/sh", "-c"]
          args:
            - planfig run /scenes --runs 100 --threads 4
              --shard auto --shard-count 8 --out /results/shards/$(JOB_COMPLETION_INDEX)
          resources:
            requests: { cpu: "4", memory: 1Gi }
          volumeMounts:
            - { name: results, mountPath: /results }
      volumes:
        - name: results
          persistentVolumeClaim: { claimName: planfig-results }
