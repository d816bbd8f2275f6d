# Duet as a studio deployment: two server processes behind one address (nginx), metadata in
# PostgreSQL, clip and result bytes in SeaweedFS's S3 gateway. The embedded default (SQLite
# and files in one container) is the Dockerfile's `docker run` instead.
# SPDX-License-Identifier: GPL-3.0-or-later
#
#   docker compose up --build        then http://localhost:8080
#
# Change the passwords and keys below (and in deploy/s3.json) before exposing this anywhere.
services:
  db:
    image: postgres:15-bookworm
    environment:
      POSTGRES_USER: duet
      POSTGRES_PASSWORD: duet-change-me
      POSTGRES_DB: duet
    volumes: [ "pg-data:/var/lib/postgresql/data" ]
    healthcheck:
      test: [ "CMD-SHELL", "pg_isready -U duet -d duet" ]
      interval: 2s
      retries: 30

  s3:
    image: chrislusf/seaweedfs:latest
    command: server -dir=/data -s3 -s3.port=8333 -s3.config=/etc/seaweedfs/s3.json -master.volumeSizeLimitMB=1024
    volumes:
      - "s3-data:/data"
      - "./deploy/s3.json:/etc/seaweedfs/s3.json:ro"

  server:
    build: .
    deploy: { replicas: 2 } # any number: they share everything through db and s3
    environment:
      DATABASE_URL: postgres://duet:duet-change-me@db:5432/duet
      S3_ENDPOINT: http://s3:8333
      S3_BUCKET: duet
      AWS_REGION: us-east-1
      AWS_ACCESS_KEY_ID: duet
      AWS_SECRET_ACCESS_KEY: duet-change-me
    depends_on:
      db: { condition: service_healthy }
      s3: { condition: service_started }
    restart: unless-stopped # the object store may still be starting on the first try

  proxy:
    image: nginx:1.27-bookworm
    ports: [ "8080:8080" ]
    volumes: [ "./deploy/nginx.conf:/etc/nginx/conf.d/default.conf:ro" ]
    depends_on: [ server ]

volumes:
  pg-data:
  s3-data:
