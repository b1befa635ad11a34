# furrow in a container: one image with furrow-server, furrow-worker and the furrow CLI.
#   docker build -f deploy/docker/Dockerfile -t furrow .
FROM debian:12 AS build
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      cmake ninja-build pkgconf g++ libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev \
      protobuf-compiler grpc-proto libeigen3-dev libspdlog-dev libsqlite3-dev libcli11-dev \
      nlohmann-json3-dev libyaml-cpp-dev nodejs npm && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
# The CLI compiles the dashboard's pages and uPlot in (its report and export: docs/dashboards.md,
# "Standalone files"): uPlot comes from the npm registry, pinned by dashboard/package-lock.json.
RUN cd dashboard && npm ci --omit=dev --no-audit --no-fund --loglevel=error
RUN cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release -DFURROW_TESTS=OFF \
 && cmake --build /build --target furrow-server furrow-worker furrow

FROM debian:12-slim
RUN apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libgrpc++1.51 libgrpc29 libprotobuf32 libspdlog1.10 libfmt9 libsqlite3-0 libyaml-cpp0.7 \
      libgomp1 ca-certificates && rm -rf /var/lib/apt/lists/* \
 && useradd --system --create-home --home-dir /var/lib/furrow furrow
COPY --from=build /build/server/furrow-server /build/worker/furrow-worker /build/client/furrow /usr/local/bin/
USER furrow
WORKDIR /var/lib/furrow
VOLUME /var/lib/furrow
EXPOSE 50551
# The server inside a container must listen beyond loopback: give it --tokens (and TLS when the
# network is not private). The compose file and the Kubernetes manifests do.
ENTRYPOINT ["/usr/local/bin/furrow-server"]
CMD ["--db", "/var/lib/furrow/furrow.db", "--listen", "0.0.0.0", "--port", "50551", "--tokens", "/run/secrets/furrow-tokens"]
