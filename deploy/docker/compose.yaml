# One server and N workers on one Docker host:
#   printf 'CLIENT-TOKEN client me\nWORKER-TOKEN worker pool\n' > deploy/docker/tokens
#   printf 'WORKER-TOKEN\n' > deploy/docker/worker-token
#   docker compose -f deploy/docker/compose.yaml up -d --scale worker=4
#   FURROW_TOKEN=CLIENT-TOKEN furrow --server 127.0.0.1:50551 submit sweep.yaml --wait
services:
  server:
    build: {context: ../.., dockerfile: deploy/docker/Dockerfile}
    image: furrow
    command: ["--db", "/var/lib/furrow/furrow.db", "--listen", "0.0.0.0", "--port", "50551",
              "--tokens", "/run/secrets/furrow-tokens"]
    ports: ["127.0.0.1:50551:50551"]   # the CLI on the host; workers use the compose network
    volumes: ["furrow-data:/var/lib/furrow"]
    secrets: [furrow-tokens]
    stop_grace_period: 30s
    restart: unless-stopped
  worker:
    image: furrow
    depends_on: [server]
    entrypoint: ["/usr/local/bin/furrow-worker"]
    command: ["--server", "server:50551", "--token-file", "/run/secrets/furrow-worker-token",
              "--bed-cache", "/tmp/beds"]
    environment: {OMP_NUM_THREADS: "2"}
    secrets: [furrow-worker-token]
    stop_grace_period: 20s   # SIGTERM hands the current run back
    restart: unless-stopped
volumes:
  furrow-data: {}
secrets:
  furrow-tokens: {file: ./tokens}
  furrow-worker-token: {file: ./worker-token}
