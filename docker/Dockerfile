# syntax=docker/dockerfile:1
# mpseq in three stages on Debian bookworm — the same distribution and packages as the development
# machines and CI, so the image runs exactly what the tests ran:
#   build    compiles `mpseq` from the checkout with Debian's toolchain and -dev packages;
#   runtime  (default) the binary, the web UI and the tic-tac-toe example on bookworm-slim with only
#            the shared libraries it links, as a non-root user, with a data volume and a HEALTHCHECK;
#   proxy    Debian's nginx with docker/nginx.conf, the front of docker/compose.yaml.
# Build from the repository root:  docker build -f docker/Dockerfile -t mpseq .

FROM debian:bookworm AS build
ARG DEBIAN_FRONTEND=noninteractive
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      cmake make g++ pkg-config libcpp-httplib-dev nlohmann-json3-dev libeigen3-dev libspdlog-dev libfmt-dev \
      libvalijson-dev prometheus-cpp-dev libcli11-dev libsqlite3-dev libpq-dev libssl-dev \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
# Tests and benchmarks are CI's job; the image only needs the binary.
RUN cmake -S . -B /build -DCMAKE_BUILD_TYPE=Release -DMPSEQ_BUILD_TESTS=OFF -DMPSEQ_BUILD_BENCH=OFF \
 && cmake --build /build -j"$(nproc)" --target mpseq \
 && strip /build/mpseq

FROM debian:bookworm-slim AS runtime
ARG DEBIAN_FRONTEND=noninteractive
# Exactly the libraries `mpseq` links (docker/check_runtime_deps.sh compares this list with ldd).
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libcpp-httplib0.11 libspdlog1.10 libfmt9 libsqlite3-0 libpq5 libssl3 libprometheus-cpp-core1.0 \
 && rm -rf /var/lib/apt/lists/*
# A fixed, unprivileged uid/gid so that a bind-mounted data directory can be chowned to it.
RUN groupadd --system --gid 10001 mpseq \
 && useradd --system --uid 10001 --gid mpseq --home-dir /var/lib/mpseq --shell /usr/sbin/nologin mpseq \
 && install -d -o mpseq -g mpseq -m 0750 /var/lib/mpseq
COPY --from=build /build/mpseq /usr/local/bin/mpseq
COPY server/web /usr/share/mpseq/web
COPY examples /usr/share/mpseq/examples
COPY docker/healthcheck.sh /usr/local/bin/mpseq-healthcheck
# Every option of `mpseq serve` has an MPSEQ_* variable (server/config.cpp); these are the image's
# defaults. Listen on every interface of the container; the proxy or the host decides who reaches it.
ENV MPSEQ_HOST=0.0.0.0 \
    MPSEQ_PORT=8080 \
    MPSEQ_DATA_DIR=/var/lib/mpseq \
    MPSEQ_WEB_DIR=/usr/share/mpseq/web \
    MPSEQ_PRELOAD=/usr/share/mpseq/examples/tictactoe
# The SQLite store (WAL): keep it on a volume so uploads survive a new container.
VOLUME ["/var/lib/mpseq"]
USER mpseq:mpseq
WORKDIR /var/lib/mpseq
EXPOSE 8080
# /healthz answers 200 while the process serves; bash's /dev/tcp needs no curl in the image.
HEALTHCHECK --interval=10s --timeout=3s --start-period=10s --retries=3 CMD ["/usr/local/bin/mpseq-healthcheck"]
# SIGTERM drains: /readyz goes 503, in-flight evaluations finish (`--drain-timeout`, 30 s).
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/local/bin/mpseq"]
CMD ["serve"]

FROM debian:bookworm-slim AS proxy
ARG DEBIAN_FRONTEND=noninteractive
RUN apt-get update \
 && apt-get install -y --no-install-recommends nginx \
 && rm -rf /var/lib/apt/lists/* \
 && rm -f /etc/nginx/sites-enabled/default \
 && groupadd --system --gid 10002 proxy-user \
 && useradd --system --uid 10002 --gid proxy-user --no-create-home --shell /usr/sbin/nologin proxy-user
COPY docker/nginx.conf docker/mpseq-listen.conf docker/mpseq-upstreams.conf /etc/nginx/
COPY docker/healthcheck.sh /usr/local/bin/proxy-healthcheck
USER proxy-user:proxy-user
EXPOSE 8080
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 \
  CMD ["/usr/local/bin/proxy-healthcheck", "/nginx-healthz"]
# The pid file is given here, not in nginx.conf, so the same nginx.conf serves the loopback test.
CMD ["nginx", "-g", "daemon off; pid /tmp/mpseq-nginx.pid;"]
