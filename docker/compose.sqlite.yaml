# The small option: two replicas, each with its own SQLite volume, and Debian's nginx in front.
#   docker compose -f docker/compose.sqlite.yaml up --build   then  curl http://127.0.0.1:8080/healthz
# (docker/compose.yaml is the shared-store setup: one PostgreSQL for every replica.)
# Every sequence request that carries its grammar and library inline (or names the preloaded
# tic-tac-toe resources) can be served by either replica; see docs/scaling.md for uploads by id.
name: mpseq

x-mpseq: &mpseq
  build:
    context: ..
    dockerfile: docker/Dockerfile
    target: runtime
  image: mpseq:latest
  restart: unless-stopped
  environment:
    MPSEQ_LOG_LEVEL: info
    # Writes need `Authorization: Bearer <token>` when a token is set; put it in a file, not a flag.
    # MPSEQ_API_TOKEN_FILE: /run/secrets/mpseq_token
  # Connection threads and the evaluation pool are sized for the container's CPUs by default
  # (`--threads` = cores); cap the container rather than the flags.
  cpus: "2"
  mem_limit: 1g
  read_only: true
  tmpfs:
    - /tmp
  cap_drop: [ALL]
  security_opt: ["no-new-privileges:true"]
  stop_grace_period: 35s  # mpseq drains for up to 30 s (`--drain-timeout`) on SIGTERM
  expose: ["8080"]

services:
  mpseq-1:
    <<: *mpseq
    volumes:
      - mpseq-data-1:/var/lib/mpseq

  mpseq-2:
    <<: *mpseq
    volumes:
      - mpseq-data-2:/var/lib/mpseq

  proxy:
    build:
      context: ..
      dockerfile: docker/Dockerfile
      target: proxy
    image: mpseq-proxy:latest
    restart: unless-stopped
    ports:
      - "127.0.0.1:8080:8080"
    read_only: true
    tmpfs:
      - /tmp:uid=10002,gid=10002
    cap_drop: [ALL]
    security_opt: ["no-new-privileges:true"]
    depends_on:
      mpseq-1:
        condition: service_healthy
      mpseq-2:
        condition: service_healthy

volumes:
  mpseq-data-1:
  mpseq-data-2:
