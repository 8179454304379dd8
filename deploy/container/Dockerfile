# vpr-matcher and vpr-extractor in a container (docs/deployment.md, "Containers"). Two stages: the
# first builds a portable .deb from this checkout (no -march=native, as any package), the second is
# Debian bookworm-slim with that .deb installed, so the image holds exactly what the package holds
# and apt resolves its Depends. Build from the repository root:
#   docker build -f deploy/container/Dockerfile -t vpr:0.1.0 .
# (or docker compose -f deploy/container/compose.yaml build). No network is used after apt.
FROM debian:bookworm AS build
RUN apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
      build-essential cmake ninja-build pkg-config dpkg-dev file \
      libopencv-dev libeigen3-dev zlib1g-dev libjpeg-dev libtiff-dev libcli11-dev \
      libfastrtps-dev fastddsgen libssl-dev libtinyxml2-dev prometheus-cpp-dev \
    && rm -rf /var/lib/apt/lists/*
COPY . /src
RUN cmake -S /src -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX=/usr \
      -DVPR_NATIVE_ARCH=OFF -DVPR_BUILD_TESTS=OFF -DVPR_BUILD_BENCH=OFF \
    && cmake --build /build --target vpr vpr-matcher vpr-extractor vpr_matcher_client \
    && cd /build && cpack -G DEB

FROM debian:bookworm-slim
COPY --from=build /build/vpr_*_amd64.deb /tmp/
RUN apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
      /tmp/vpr_*_amd64.deb \
    && rm -rf /var/lib/apt/lists/* /tmp/*.deb \
    # One fixed uid for every vpr container: Fast DDS shared-memory segments are files in /dev/shm
    # that the peer must be allowed to open.
    && useradd --system --uid 990 --home-dir /var/lib/vpr --create-home --shell /usr/sbin/nologin vpr \
    && mkdir -p /etc/vpr /usr/local/share/vpr/models
# /etc/vpr: vocabulary and DDS profile (mounted); /var/lib/vpr: the matcher's database (a volume);
# /usr/local/share/vpr/models: the network files the model specs name (mounted, read-only).
ENV VPR_SHARED_DIR=/usr/local/share/vpr
USER vpr
WORKDIR /var/lib/vpr
# SIGTERM is a clean stop for both (the matcher saves its database): docker stop's default.
STOPSIGNAL SIGTERM
CMD ["vpr", "--help"]
