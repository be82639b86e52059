#!/usr/bin/env bash
# Installs the `gabortrace` Python module for Debian's python3 (the interpreter it is built
# for, with numpy from install-deps.sh): builds it if needed, then copies it into that
# interpreter's user site-packages. Usage: bash scripts/install-python.sh
set -euo pipefail
cd "$(dirname "$0")/.."
shopt -s nullglob
modules=(build/src/python/gabortrace.cpython-*.so)
if [ ${#modules[@]} -eq 0 ]; then
  bash scripts/build.sh
  modules=(build/src/python/gabortrace.cpython-*.so)
fi
site="$(/usr/bin/python3 -m site --user-site)"
mkdir -p "$site"
cp "${modules[0]}" "$site/"
# Its OpenImageIO module (image reads, FFTs, ...), found beside it (src/imageio/oiio_module.h).
cp build/src/app/gabortrace_oiio.so "$site/"
/usr/bin/python3 -c "import gabortrace; print('installed', gabortrace.__file__)"
