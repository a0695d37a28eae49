#!/usr/bin/env bash
# Installs what Partus needs on Debian 12 and is quick when everything is already there.
# Usage: deploy/install-deps.sh            (build, run and test dependencies)
set -euo pipefail
cd "$(dirname "$0")/.."

debian_packages=(
  build-essential pkg-config
  libwebsockets-dev libjansson-dev libccd-dev libsuitesparse-dev libmeshoptimizer-dev zlib1g-dev
  libopenblas0-openmp
  python3 python3-websockets
  chromium
  clang libclang-rt-14-dev
  nginx-light openssl
)
# CHOLMOD's supernodal factorisation is dense BLAS work: without OpenBLAS, Debian serves it the
# reference BLAS, several times slower. The OpenMP build keeps to OMP_NUM_THREADS, as the engine
# does.
# Node.js may come with the machine image rather than from Debian.
command -v npm >/dev/null 2>&1 || debian_packages+=(nodejs npm)

missing=()
for p in "${debian_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing Debian packages: ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# npm packages from the committed lockfile, only when the lockfile is newer than the install.
for dir in web tests/e2e; do
  if [ -f "$dir/package-lock.json" ]; then
    stamp="$dir/node_modules/.partus-installed"
    if [ ! -f "$stamp" ] || [ "$dir/package-lock.json" -nt "$stamp" ]; then
      echo "install-deps: npm ci in $dir"
      (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
      touch "$stamp"
    fi
  fi
done
