# The uvd image for batch jobs (deploy/k8s): Debian 12, the same install script as CI and the
# README, built and installed into /usr/local. Build from the repository root:
#   docker build -f deploy/Dockerfile -t uvd:0.1 .
FROM debian:12
COPY . /src
WORKDIR /src
RUN deploy/install_deps.sh \
 && deploy/build.sh \
 && cmake --install build --prefix /usr/local \
 && rm -rf build /var/lib/apt/lists/*
WORKDIR /
ENTRYPOINT ["uvd"]
