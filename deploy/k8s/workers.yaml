# Workers: stateless, scaled by replicas (kubectl scale deployment furrow-worker --replicas=20).
# A pod that is stopped hands its run back (SIGTERM); one that dies loses its lease, which
# expires and requeues the run.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: furrow-worker
spec:
  replicas: 4
  selector:
    matchLabels: {app: furrow-worker}
  template:
    metadata:
      labels: {app: furrow-worker}
    spec:
      terminationGracePeriodSeconds: 20
      securityContext: {runAsNonRoot: true}
      containers:
        - name: worker
          image: furrow:latest
          command: ["/usr/local/bin/furrow-worker"]
          args: ["--server", "furrow-server:50551", "--token-file", "/etc/furrow/worker-token",
                 "--threads", "4", "--bed-cache", "/cache/beds"]
          env:
            - {name: OMP_NUM_THREADS, value: "4"}
          volumeMounts:
            - {name: token, mountPath: /etc/furrow, readOnly: true}
            - {name: cache, mountPath: /cache}
          resources:
            requests: {cpu: "4", memory: 2Gi}
            limits: {cpu: "4", memory: 4Gi}
      volumes:
        - name: token
          secret:
            secretName: furrow-tokens
            items: [{key: worker-token, path: worker-token}]
        - name: cache
          emptyDir: {}
