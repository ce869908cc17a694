# mpseq on one shared store: PostgreSQL 15 (the official image, built on Debian bookworm; any
# PostgreSQL >= 13 works), two replicas on it, and Debian's nginx in front. Every replica sees every
# upload, name, delete, sequence result and job; a job survives the replica that ran it.
#   docker compose -f docker/compose.yaml up --build        then  curl http://127.0.0.1:8080/healthz
# The small option without a database: docker/compose.sqlite.yaml. See docs/scaling.md.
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
    # libpq reads the URI (and PGPASSWORD, PGSSLMODE, ... as it documents). A replica waits for the
    # database at start, answering /readyz 503 meanwhile, and migrates its schema under a lock.
    MPSEQ_STORE: postgresql://mpseq@postgres:5432/mpseq
    PGPASSFILE: /run/secrets/mpseq_pgpass
    MPSEQ_STORE_POOL: "8"
    MPSEQ_JOB_LEASE_MS: "10000"
    # Writes need `Authorization: Bearer <token>` when a token is set; put it in a file, not a flag.
    # MPSEQ_API_TOKEN_FILE: /run/secrets/mpseq_token
  secrets: [mpseq_pgpass]
  cpus: "2"
  mem_limit: 1g
  read_only: true
  tmpfs:
    - /tmp
  cap_drop: [ALL]
  security_opt: ["no-new-privileges:true"]
  stop_grace_period: 35s  # mpseq drains for up to 30 s (`--drain-timeout`) on SIGTERM
  expose: ["8080"]
  depends_on:
    postgres:
      condition: service_healthy

services:
  postgres:
    image: postgres:15-bookworm
    restart: unless-stopped
    environment:
      POSTGRES_USER: mpseq
      POSTGRES_DB: mpseq
      POSTGRES_PASSWORD_FILE: /run/secrets/mpseq_db_password
    secrets: [mpseq_db_password]
    volumes:
      - mpseq-postgres:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD", "pg_isready", "-U", "mpseq", "-d", "mpseq"]
      interval: 5s
      timeout: 3s
      retries: 10
    expose: ["5432"]

  # No volumes of their own: everything they store is in PostgreSQL, so they are interchangeable.
  mpseq-1:
    <<: *mpseq
  mpseq-2:
    <<: *mpseq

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

# Write the password once: echo 'secret' > docker/secrets/db_password, and the libpq password
# file: echo 'postgres:5432:mpseq:mpseq:secret' > docker/secrets/pgpass (chmod 600 both).
secrets:
  mpseq_db_password:
    file: ./secrets/db_password
  mpseq_pgpass:
    file: ./secrets/pgpass

volumes:
  mpseq-postgres:
