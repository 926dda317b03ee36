# The merge step of kubernetes.yaml: after `kubectl wait --for=condition=complete
# job/planfig-shards`, merge the shard folders on the shared volume and build the report.
apiVersion: batch/v1
kind: Job
metadata:
  name: planfig-merge
  labels: { step: merge }
spec:
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: ghcr.io/example/planfig:latest
          command: ["/bin/sh", "-c"]
          args:
            - planfig merge /results/shards/* --out /results/out &&
              planfig report --results /results/out/results.json
          volumeMounts:
            - { name: results, mountPath: /results }
      volumes:
        - name: results
          persistentVolumeClaim: { claimName: planfig-results }
