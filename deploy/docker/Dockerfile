# datri container images on Debian 12, two targets:
#   runtime        every process of the distributed system but the trainer (datri-target,
#                  datri-agent, datri-channel, datri-estimator, datri-launch, the tools) plus the
#                  scenarios and policies; no libtorch. The default image of docker-compose.yml.
#   runtime-torch  the same with libtorch and datri-trainer (compose profile `training`).
#
#   docker build -f deploy/docker/Dockerfile --target runtime -t datri:latest .   (repo root)
#   docker build -f deploy/docker/Dockerfile --target runtime-torch -t datri-torch:latest .
#
# Build arguments:
#   BASE_IMAGE  Debian 12 base of every stage (default debian:bookworm from the registry;
#               deploy/docker/e2e.sh passes a locally imported debootstrap image)
#   DATRI_JOBS  parallel compile jobs (default: all cores of the build machine)
#
# Stage "build" installs the dependencies without torch and without the test-only packages
# (deploy/install-deps.sh --no-torch --no-tests) and builds with deploy/build.sh (Release, no
# tests, no benchmarks). Stage "build-torch" starts from it, adds libtorch and rebuilds with
# DATRI_WITH_TORCH=ON, which only compiles the trainer targets. The runtime stages install only
# the Debian packages that own the shared libraries the binaries load (found with ldd + dpkg -S
# in the build stage), so versions match the build exactly. The torch stages come last: the
# classic builder (docker-compose 1.x, e2e.sh) builds every stage before the target, so building
# `runtime` never installs libtorch.
ARG BASE_IMAGE=debian:bookworm

FROM ${BASE_IMAGE} AS build
ARG DATRI_JOBS=
ENV DEBIAN_FRONTEND=noninteractive
# Dependencies first (their own layer: rebuilt only when install-deps.sh changes).
COPY deploy/install-deps.sh /tmp/install-deps.sh
RUN /tmp/install-deps.sh --no-torch --no-tests \
 && apt-get clean && rm -rf /var/lib/apt/lists/*
COPY . /src
# The build tree lives outside /src so a host build folder in the context cannot interfere.
RUN DATRI_BUILD_DIR=/build DATRI_JOBS="${DATRI_JOBS:-$(nproc)}" /src/deploy/build.sh \
      -DDATRI_WITH_TORCH=OFF -DDATRI_BUILD_TESTS=OFF -DDATRI_BUILD_BENCHMARKS=OFF
# Collect the installable tree: binaries, scenarios, DDS profiles, policies (repo layout kept
# under /opt/datri/share so relative policy paths in scenarios resolve as in the repo), and the
# list of runtime packages.
RUN /src/deploy/docker/collect.sh /build /src /opt/datri

FROM ${BASE_IMAGE} AS runtime-base
ENV DEBIAN_FRONTEND=noninteractive \
    PATH=/opt/datri/bin:$PATH \
    OPENBLAS_NUM_THREADS=1 \
    DATRI_DDS_INTERFACE=""
# Reports go to /reports (a volume in docker-compose.yml); scenarios are under
# /opt/datri/share/deploy/scenarios.
RUN mkdir -p /reports
WORKDIR /opt/datri/share
CMD ["datri-launch", "--help"]

FROM runtime-base AS runtime
COPY --from=build /opt/datri/runtime-packages.txt /opt/datri/runtime-packages.txt
RUN apt-get update \
 && apt-get install -y --no-install-recommends $(cat /opt/datri/runtime-packages.txt) \
 && apt-get clean && rm -rf /var/lib/apt/lists/*
COPY --from=build /opt/datri /opt/datri

FROM build AS build-torch
ARG DATRI_JOBS=
RUN /tmp/install-deps.sh --no-tests \
 && apt-get clean && rm -rf /var/lib/apt/lists/*
RUN DATRI_BUILD_DIR=/build DATRI_JOBS="${DATRI_JOBS:-$(nproc)}" /src/deploy/build.sh \
      -DDATRI_WITH_TORCH=ON -DDATRI_BUILD_TESTS=OFF -DDATRI_BUILD_BENCHMARKS=OFF
RUN rm -rf /opt/datri && /src/deploy/docker/collect.sh /build /src /opt/datri

FROM runtime-base AS runtime-torch
COPY --from=build-torch /opt/datri/runtime-packages.txt /opt/datri/runtime-packages.txt
RUN apt-get update \
 && apt-get install -y --no-install-recommends $(cat /opt/datri/runtime-packages.txt) \
 && apt-get clean && rm -rf /var/lib/apt/lists/*
COPY --from=build-torch /opt/datri /opt/datri
