#!/bin/sh
# Installs whatever navmc needs from Debian 12's archive; does nothing when all is present.
# Idempotent: checks each package with dpkg-query first, runs apt-get only for the missing ones.
set -eu
PKGS="cmake g++ make libeigen3-dev libhdf5-dev libyaml-cpp-dev libcli11-dev libgtest-dev \
python3 python3-h5py python3-matplotlib python3-numpy hdf5-tools ccache"
[ "${NAVMC_SETUP_EXTRA:-}" ] && PKGS="$PKGS $NAVMC_SETUP_EXTRA"
missing=""
for p in $PKGS; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $p"
  fi
done
if [ -z "$missing" ]; then
  exit 0
fi
echo "setup: installing$missing" >&2
SUDO=""
if [ "$(id -u)" != "0" ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq >&2
# shellcheck disable=SC2086
$SUDO apt-get install -y -qq --no-install-recommends $missing >&2
