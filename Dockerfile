# The touchdown image of deploy/kubernetes/: the portable binary on the PATH, the shipped
# campaigns in /opt/touchdown, the software Vulkan driver (lavapipe) for `--device auto` on a
# node without a GPU, and a non-root user (10001) that the restricted Pod Security profile runs.
#
#   docker build -t registry.example.com/touchdown:0.1.0 .      (or: podman build, buildah bud)
#   docker run --rm registry.example.com/touchdown:0.1.0 run campaigns/naca1154-monte-carlo.toml \
#       --out /tmp/quick-start
#
# .ci/check-container runs the runtime stage's commands in a Debian root file system made with
# debootstrap, where no container engine runs, and starts the binary there as user 10001.

# --- build: the portable binary (glibc 2.28 and later), as docs/user-guide.md builds it.
FROM rust:1.95-bookworm AS build
RUN apt-get update && apt-get install -y --no-install-recommends python3-pip \
    && python3 -m pip install --break-system-packages ziglang cargo-zigbuild
WORKDIR /src
COPY . .
RUN cargo zigbuild --release --locked --bin touchdown --target x86_64-unknown-linux-gnu.2.28 \
    && cp target/x86_64-unknown-linux-gnu/release/touchdown /touchdown

# --- runtime: slim Debian with lavapipe; the binary and the campaigns, owned by root.
FROM debian:bookworm-slim AS runtime
RUN apt-get update && apt-get install -y --no-install-recommends mesa-vulkan-drivers libvulkan1 \
    && rm -rf /var/lib/apt/lists/* \
    && useradd --uid 10001 --user-group --no-create-home --shell /usr/sbin/nologin touchdown
COPY --from=build /touchdown /usr/local/bin/touchdown
COPY campaigns /opt/touchdown/campaigns
# lavapipe wants a runtime directory; /tmp is the one writable place in a read-only pod.
ENV XDG_RUNTIME_DIR=/tmp
WORKDIR /opt/touchdown
USER 10001:10001
ENTRYPOINT ["touchdown"]
CMD ["--help"]
