# kubectl apply -k deploy/k8s   (build and push the image from deploy/docker/Dockerfile first)
resources:
  - tokens-secret.yaml
  - server.yaml
  - workers.yaml
