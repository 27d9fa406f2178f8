# tasksync image. Build stage: the packages of deploy/install-deps.sh, CMake, the `tasksync`
# binary (no tests). Runtime stage: the packages of the shared libraries the binary links, the
# binary, the scenarios and the Cyclone configs.
#
#   docker build --network host -f deploy/docker/Dockerfile -t tasksync .    (from the repo root)
#
# --network host: apt reaches the archive only through the host's network. The base image is
# built locally by deploy/docker/base-image.sh when Docker Hub is out of reach.
FROM debian:bookworm-slim AS build
# Marks this project's images, so deploy/docker/test-compose.sh can prune the stale ones.
LABEL org.tasksync.stage=build
# The project's one package list, so the image follows it (the few packages only the tests use
# come along; they stay in this stage).
COPY deploy/install-deps.sh /tmp/install-deps.sh
RUN /tmp/install-deps.sh && rm -rf /var/lib/apt/lists/*
WORKDIR /src
# Only what the binary is built from, so edits to tests/ or docs/ keep the build layer cached.
# deploy/cyclonedds: its configs are compiled in.
COPY CMakeLists.txt ./
COPY proto proto
COPY plant plant
COPY netem netem
COPY agent agent
COPY deploy/cyclonedds deploy/cyclonedds
ARG JOBS=2
RUN cmake -S . -B /build -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF >/dev/null \
 && cmake --build /build -j"$JOBS" --target tasksync \
 && strip /build/agent/cli/tasksync
# The runtime packages, from the libraries the binary links (Debian's dpkg-shlibdeps, which wants
# a debian/control to exist), so the list follows the code: "pkg (>= v), a | b" -> "pkg a".
RUN mkdir -p /tmp/shlibs/debian && touch /tmp/shlibs/debian/control && cd /tmp/shlibs \
 && dpkg-shlibdeps -O /build/agent/cli/tasksync \
    | sed -e 's/^shlibs:Depends=//' -e 's/([^)]*)//g' -e 's/|[^,]*//g' -e 's/,/ /g' >/build/runtime-packages \
 && echo "runtime packages: $(cat /build/runtime-packages)"

FROM debian:bookworm-slim
LABEL org.tasksync.stage=runtime
COPY --from=build /build/runtime-packages /tmp/runtime-packages
RUN apt-get update -q \
 && xargs -a /tmp/runtime-packages env DEBIAN_FRONTEND=noninteractive \
      apt-get install -y -q --no-install-recommends \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages
COPY --from=build /build/agent/cli/tasksync /usr/local/bin/tasksync
# Fail the build, not the first run, if a shared library is missing.
RUN if ldd /usr/local/bin/tasksync | grep 'not found'; then exit 1; fi
COPY deploy/scenarios /etc/tasksync/scenarios
COPY deploy/cyclonedds /etc/tasksync/cyclonedds
WORKDIR /etc/tasksync
ENTRYPOINT ["tasksync"]
CMD ["--help"]
