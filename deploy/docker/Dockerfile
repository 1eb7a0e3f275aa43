# The strahl command-line renderer as a container image, in two stages: build the `strahl`
# binary with the Rust toolchain, then copy it alone into a slim Debian (it links only libc,
# libm and libgcc_s). From the repository root:
#
#   docker build -f deploy/docker/Dockerfile -t strahl:0.1.0 .
#   docker run --rm -v "$PWD/out:/work" strahl:0.1.0 strahl render --out /work/box.png
FROM rust:1.87-slim-bookworm AS build
WORKDIR /src
COPY . .
RUN cargo build --release --locked -p strahl-cli \
    && strip target/release/strahl

FROM debian:bookworm-slim
COPY --from=build /src/target/release/strahl /usr/local/bin/strahl
RUN useradd --create-home --uid 1000 strahl
USER strahl
WORKDIR /work
CMD ["strahl", "--help"]
