# hvcast-server on a CUDA runtime base. The binaries come from the portable bundle (built on
# Debian 12 by deploy/bundle.sh, with every shared library they need but glibc), so the image
# needs no compiler and no package downloads beyond its base:
#   bash deploy/bundle.sh bundle
#   docker build -f deploy/Dockerfile -t hvcast-server .
#   docker run --gpus all -p 50051:50051 -v $PWD/scenes:/scenes:ro \
#     -e HVCAST_API_TOKEN=secret hvcast-server
# Not built on the project's machines (they have no container engine); see deploy/README.md.
FROM nvidia/cuda:13.0.0-runtime-ubuntu24.04

COPY bundle/bin/ /opt/hvcast/bin/
COPY bundle/lib/ /opt/hvcast/lib/
COPY data/ /opt/hvcast/data/
COPY deploy/entrypoint.sh /opt/hvcast/entrypoint.sh

ENV LD_LIBRARY_PATH=/opt/hvcast/lib \
    HVCAST_DATA_DIR=/opt/hvcast/data \
    HVCAST_LISTEN=0.0.0.0:50051 \
    HVCAST_BACKEND=auto \
    HVCAST_SCENES=/scenes \
    HVCAST_MAX_SESSIONS=256 \
    HVCAST_MAX_VIEWERS=512 \
    HVCAST_MAX_SIDE=3840 \
    HVCAST_API_TOKEN=

RUN mkdir -p /scenes && useradd --system --no-create-home hvcast
USER hvcast
EXPOSE 50051

# ListScenes through the thin client: answers once the server serves.
HEALTHCHECK --interval=15s --timeout=5s --start-period=20s --retries=3 \
  CMD /opt/hvcast/bin/hvcast-client --server 127.0.0.1:50051 \
      ${HVCAST_API_TOKEN:+--api-token "$HVCAST_API_TOKEN"} list > /dev/null || exit 1

ENTRYPOINT ["/opt/hvcast/entrypoint.sh"]
