# vpr-matcher and vpr-extractor as containers on one host (docs/deployment.md, "Containers"):
#   docker compose -f deploy/container/compose.yaml up -d --build
# Needs next to this file (or set the variables): config/vocabulary.vocab (the matcher's and every
# extractor's vocabulary, one file), models/ (the network folders the model specs name, e.g.
# models/squeezenet1.1_places365/) and, for lan/discovery-server profiles, config/<profile>.xml.
#
# DDS in containers: Fast DDS finds its peers with UDP and moves samples between processes of a host
# through shared memory (/dev/shm). network_mode: host keeps discovery and the UDP ports as on the
# host (a bridge network would hide the other robots and the loopback profile's 127.0.0.1 peers);
# ipc: host lets the containers, and DDS programs on the host (a ROS 2 camera driver, `vpr status`),
# open each other's shared-memory segments. Without ipc: host, give every DDS container one IPC
# namespace (ipc: shareable on one, ipc: "service:matcher" on the others) and a shm_size large enough
# for the segments (shm_size: 512m), or use the UDP-only profile (loopback_single_transport.xml,
# --dds-profile loopback_udp).

x-vpr: &vpr
  image: vpr:0.1.0
  build:
    context: ../..
    dockerfile: deploy/container/Dockerfile
  network_mode: host
  ipc: host
  restart: on-failure
  stop_grace_period: 2m      # the matcher writes its database on SIGTERM
  environment:
    VPR_SHARED_DIR: /usr/local/share/vpr
    # The DDS profile file; empty = the installed loopback.xml (one host). Across machines:
    # /etc/vpr/lan.xml (copied from /usr/share/vpr/dds/ and edited, docs/deployment.md section 3).
    VPR_DDS_PROFILES: ${VPR_DDS_PROFILES:-}
  volumes:
    - ${VPR_CONFIG_DIR:-./config}:/etc/vpr:ro
    - ${VPR_MODELS_DIR:-./models}:/usr/local/share/vpr/models:ro

services:
  matcher:
    <<: *vpr
    command:
      - vpr-matcher
      - --vocab=/etc/vpr/vocabulary.vocab
      - --database=/var/lib/vpr/references.vprdb
      - --domain=${VPR_DOMAIN:-0}
      - --dds-profile=${VPR_DDS_PROFILE:-loopback}
      - --id=${VPR_MATCHER_ID:-container-matcher}
      # Prometheus metrics on the host's port (network_mode: host); 0 = off (docs/deployment.md, "Metrics").
      - --metrics-port=${VPR_MATCHER_METRICS_PORT:-0}
    volumes:
      - ${VPR_CONFIG_DIR:-./config}:/etc/vpr:ro
      - ${VPR_MODELS_DIR:-./models}:/usr/local/share/vpr/models:ro
      - vpr-data:/var/lib/vpr

  extractor:
    <<: *vpr
    depends_on: [matcher]
    # A ROS 2 camera (rt/camera/image_raw) as queries; for a folder, mount it and use
    # --images=/data/images --role=reference --exit-when-done (and restart: "no").
    command:
      - vpr-extractor
      - --vocab=/etc/vpr/vocabulary.vocab
      - --domain=${VPR_DOMAIN:-0}
      - --dds-profile=${VPR_DDS_PROFILE:-loopback}
      - --dds-camera=${VPR_CAMERA:-camera}
      - --source=${VPR_SOURCE:-container-camera}
      - --role=query
      - --stats-interval-ms=60000
      - --metrics-port=${VPR_EXTRACTOR_METRICS_PORT:-0}

volumes:
  vpr-data:
