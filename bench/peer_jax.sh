#!/usr/bin/env bash
# The peer benchmark: touchdown against JAX + diffrax on the same cases (bench/peer_jax.py).
# Makes the virtual environment bench/.venv from bench/requirements.txt when it is missing or
# its pins changed, then runs the comparison; every argument goes to peer_jax.py:
#   bench/peer_jax.sh --cases 20000 --touchdown target/release/touchdown
# PYTHON names the interpreter for the environment (default python3.11, else python3; 3.11 or
# later, for tomllib).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
venv="$here/.venv"
py="${PYTHON:-$(command -v python3.11 || command -v python3)}"
if ! "$py" -c 'import sys; sys.exit(sys.version_info < (3, 11))'; then
    echo "peer_jax.sh: $py is older than Python 3.11; set PYTHON to a 3.11 interpreter" >&2
    exit 2
fi
if [ ! -x "$venv/bin/python" ] || ! cmp -s "$here/requirements.txt" "$venv/requirements.installed"; then
    rm -rf "$venv"
    "$py" -m venv "$venv"
    "$venv/bin/pip" install --quiet --disable-pip-version-check -r "$here/requirements.txt"
    cp "$here/requirements.txt" "$venv/requirements.installed"
fi
exec "$venv/bin/python" "$here/peer_jax.py" "$@"
