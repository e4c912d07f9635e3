#!/usr/bin/env bash
# Runs tests/python with the first python3 that has pytest ($OCSLAM_PYTHON, python3 on the
# PATH, /usr/bin/python3: Debian's python3-pytest); extra arguments go to pytest.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
for py in "${OCSLAM_PYTHON:-}" "$(command -v python3 || true)" /usr/bin/python3; do
  if [[ -n "$py" ]] && "$py" -c "import pytest" 2>/dev/null; then
    cd "$here"
    exec "$py" -m pytest -q -p no:cacheprovider "$@" .
  fi
done
echo "run-pytest.sh: no python3 with pytest (apt-get install python3-pytest)" >&2
exit 1
