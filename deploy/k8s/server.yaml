# The server: ONE replica (one process, one SQLite file) with a persistent volume for the file.
# SQLite needs a local-disk volume (ReadWriteOnce block storage), not NFS.
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: furrow-server
spec:
  serviceName: furrow-server
  replicas: 1
  selector:
    matchLabels: {app: furrow-server}
  template:
    metadata:
      labels: {app: furrow-server}
    spec:
      terminationGracePeriodSeconds: 30
      securityContext: {runAsNonRoot: true, fsGroup: 999}
      containers:
        - name: server
          image: furrow:latest
          # Plaintext inside the cluster network: the server refuses tokens over plaintext on a
          # non-loopback address unless told so. Give --tls-cert / --tls-key (a mounted secret)
          # and drop --insecure-plaintext-remote when traffic leaves the cluster.
          args: ["--db", "/var/lib/furrow/furrow.db", "--listen", "0.0.0.0", "--port", "50551",
                 "--tokens", "/etc/furrow/tokens", "--insecure-plaintext-remote"]
          ports: [{name: grpc, containerPort: 50551}]
          volumeMounts:
            - {name: data, mountPath: /var/lib/furrow}
            - {name: tokens, mountPath: /etc/furrow, readOnly: true}
          readinessProbe:
            grpc: {port: 50551}     # gRPC health checking is built into the server
            periodSeconds: 5
          livenessProbe:
            grpc: {port: 50551}
            periodSeconds: 20
          resources:
            requests: {cpu: 500m, memory: 512Mi}
      volumes:
        - name: tokens
          secret:
            secretName: furrow-tokens
            items: [{key: tokens, path: tokens}]
  volumeClaimTemplates:
    - metadata: {name: data}
      spec:
        accessModes: [ReadWriteOnce]
        resources:
          requests: {storage: 20Gi}
---
apiVersion: v1
kind: Service
metadata:
  name: furrow-server
spec:
  selector: {app: furrow-server}
  ports: [{name: grpc, port: 50551, targetPort: grpc}]
