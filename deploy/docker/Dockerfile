# datri container image: every process of the distributed system (datri-target, datri-agent,
# datri-channel, datri-estimator, datri-trainer when built with torch, datri-launch) plus the
# scenarios and policies, on Debian 12.
#
#   docker build -f deploy/docker/Dockerfile -t datri:latest .            (from the repo root)
#   docker build -f deploy/docker/Dockerfile --build-arg DATRI_WITH_TORCH=OFF -t datri:latest .
#
# Build arguments:
#   BASE_IMAGE        Debian 12 base of both stages (default debian:bookworm from the registry;
#                     deploy/docker/e2e.sh passes a locally imported debootstrap image)
#   DATRI_WITH_TORCH  ON (default): libtorch and datri-trainer; OFF: no torch, faster build,
#                     a much smaller image, no trainer process
#   DATRI_JOBS        parallel compile jobs (default: all cores of the build machine)
#
# Stage "build" installs the dependencies with deploy/install-deps.sh and builds with
# deploy/build.sh (Release, no tests, no benchmarks). Stage "runtime" installs only the Debian
# packages that own the shared libraries the binaries load (found with ldd + dpkg -S in the build
# stage), so versions match the build exactly.
ARG BASE_IMAGE=debian:bookworm

FROM ${BASE_IMAGE} AS build
ARG DATRI_WITH_TORCH=ON
ARG DATRI_JOBS=
ENV DEBIAN_FRONTEND=noninteractive
# Dependencies first (their own layer: rebuilt only when install-deps.sh changes). Without torch
# (DATRI_WITH_TORCH=OFF in the environment), install-deps.sh leaves the torch packages out.
COPY deploy/install-deps.sh /tmp/install-deps.sh
RUN DATRI_WITH_TORCH="$DATRI_WITH_TORCH" /tmp/install-deps.sh \
 && apt-get clean && rm -rf /var/lib/apt/lists/*
COPY . /src
# The build tree lives outside /src so a host build folder in the context cannot interfere.
RUN DATRI_BUILD_DIR=/build DATRI_JOBS="${DATRI_JOBS:-$(nproc)}" /src/deploy/build.sh \
      -DDATRI_WITH_TORCH="$DATRI_WITH_TORCH" -DDATRI_BUILD_TESTS=OFF -DDATRI_BUILD_BENCHMARKS=OFF
# Collect the installable tree: binaries, scenarios, DDS profiles, policies (repo layout kept
# under /opt/datri/share so relative policy paths in scenarios resolve as in the repo), and the
# list of runtime packages.
RUN /src/deploy/docker/collect.sh /build /src /opt/datri

FROM ${BASE_IMAGE} AS runtime
ENV DEBIAN_FRONTEND=noninteractive
COPY --from=build /opt/datri/runtime-packages.txt /opt/datri/runtime-packages.txt
RUN apt-get update \
 && apt-get install -y --no-install-recommends $(cat /opt/datri/runtime-packages.txt) \
 && apt-get clean && rm -rf /var/lib/apt/lists/*
COPY --from=build /opt/datri /opt/datri
ENV PATH=/opt/datri/bin:$PATH \
    OPENBLAS_NUM_THREADS=1 \
    DATRI_DDS_INTERFACE=""
# Reports go to /reports (a volume in docker-compose.yml); scenarios are under
# /opt/datri/share/deploy/scenarios.
RUN mkdir -p /reports
WORKDIR /opt/datri/share
CMD ["datri-launch", "--help"]
