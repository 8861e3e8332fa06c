#!/usr/bin/env bash
# Sets up everything WETAGG needs on a Debian 12 machine and builds the plugin.
#
#   tools/bootstrap.sh [stable|newest|all]     (default: stable)
#
# 1. installs the Debian packages the build needs (apt-get, as root);
# 2. adds a deb-src entry derived from the machine's own apt sources (no address is
#    written in this repository) and fetches the pinned LAMMPS source package;
# 3. builds stock, unmodified LAMMPS with PLUGIN, GRANULAR, MPI, shared libs and
#    exceptions into a cache outside the clone (WETAGG_CACHE, default ~/.cache/wetagg),
#    so that a second run takes seconds;
# 4. builds wetaggplugin.so against that tree into build-<flavour>/ of the clone.
# Idempotent: every step checks whether its result already exists.
set -euo pipefail

here=$(cd "$(dirname "$0")/.." && pwd)
cache=${WETAGG_CACHE:-$HOME/.cache/wetagg}
jobs=${WETAGG_JOBS:-$(nproc)}
which=${1:-stable}

# Pinned LAMMPS source packages: Debian 12's own, and the newest in Debian unstable.
declare -A SUITE=([stable]=bookworm [newest]=unstable)
declare -A SRCVER=([stable]=20220106.git7586adbb6a+ds1-2 [newest]=20260704+dfsg-2)

say() { printf '[bootstrap] %s\n' "$*"; }
die() { printf '[bootstrap] ERROR: %s\n' "$*" >&2; exit 1; }

sudo_() { if [ "$(id -u)" = 0 ]; then "$@"; else sudo "$@"; fi; }

install_packages() {
  local pkgs=(build-essential cmake dpkg-dev xz-utils libopenmpi-dev openmpi-bin libeigen3-dev
              libgtest-dev python3 python3-numpy python3-matplotlib)
  local missing=()
  for p in "${pkgs[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then say "Debian packages: all present"; return; fi
  say "installing Debian packages: ${missing[*]}"
  sudo_ apt-get update -qq
  sudo_ env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# deb-src entry for the suites we take LAMMPS from, with the URI of the machine's
# own Debian archive entry (deb822 or one-line format).
add_deb_src() {
  local list=/etc/apt/sources.list.d/wetagg-src.sources uri=""
  if [ -f "$list" ]; then say "deb-src entry: present ($list)"; return; fi
  if [ -f /etc/apt/sources.list.d/debian.sources ]; then
    uri=$(awk '/^URIs:/{print $2; exit}' /etc/apt/sources.list.d/debian.sources)
  fi
  if [ -z "$uri" ] && [ -f /etc/apt/sources.list ]; then
    uri=$(awk '$1=="deb" && $0 !~ /security/ {for(i=2;i<=NF;i++) if($i ~ /^[a-z]+:\/\//){print $i; exit}}' /etc/apt/sources.list)
  fi
  [ -n "$uri" ] || die "cannot find a Debian archive URI in the apt sources"
  say "adding deb-src entry for bookworm and unstable from the configured archive"
  printf 'Types: deb-src\nURIs: %s\nSuites: bookworm unstable\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' \
    "$uri" | sudo_ tee "$list" >/dev/null
  sudo_ apt-get update -qq
}

fetch_source() {  # $1 flavour -> prints source dir
  # The upstream tarball inside the Debian source package is unmodified LAMMPS; we
  # unpack it ourselves rather than with dpkg-source, so no Debian patch is applied
  # (and a suite whose .dsc is missing from the archive still works).
  local fl=$1 dir="$cache/src-$1"
  if [ -f "$dir/.done" ]; then say "LAMMPS source ($fl): cached in $dir" >&2; echo "$dir/lammps"; return; fi
  add_deb_src >&2
  mkdir -p "$dir"
  say "fetching LAMMPS source package lammps=${SRCVER[$fl]} (${SUITE[$fl]})" >&2
  local orig; orig=$(ls "$dir"/lammps_*.orig.tar.* 2>/dev/null | head -n1 || true)
  if [ -z "$orig" ]; then
    (cd "$dir" && apt-get source --download-only -qq "lammps=${SRCVER[$fl]}" >&2) || true
    orig=$(ls "$dir"/lammps_*.orig.tar.* 2>/dev/null | head -n1 || true)
  fi
  [ -n "$orig" ] || die "could not download the upstream tarball of lammps=${SRCVER[$fl]}"
  say "unpacking $(basename "$orig")" >&2
  rm -rf "$dir/unpack"; mkdir -p "$dir/unpack"
  tar -xf "$orig" -C "$dir/unpack"
  local top="$dir/unpack"    # some tarballs have a top-level folder, some do not
  [ -f "$top/src/version.h" ] || top=$(find "$dir/unpack" -maxdepth 1 -mindepth 1 -type d | head -n1)
  [ -f "$top/src/version.h" ] || die "source package unpacked without src/version.h"
  ln -sfn "$top" "$dir/lammps"
  touch "$dir/.done"
  echo "$dir/lammps"
}

build_lammps() {  # $1 flavour $2 source dir
  local fl=$1 src=$2 bld="$cache/build-$1"
  if [ -x "$bld/lmp" ] && [ -f "$bld/.done" ]; then say "LAMMPS ($fl): cached in $bld"; return; fi
  say "configuring stock LAMMPS ($fl) with PLUGIN GRANULAR MPI shared exceptions"
  cmake -S "$src/cmake" -B "$bld" -DCMAKE_BUILD_TYPE=Release \
    -DBUILD_SHARED_LIBS=on -DLAMMPS_EXCEPTIONS=on -DBUILD_MPI=on -DBUILD_OMP=off \
    -DPKG_PLUGIN=on -DPKG_GRANULAR=on -DLAMMPS_SIZES=smallbig -DBUILD_TOOLS=off \
    -DBUILD_DOC=off -DWITH_JPEG=off -DWITH_PNG=off -DWITH_FFMPEG=off -DWITH_GZIP=on \
    -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" -Wno-dev >"$bld.configure.log" 2>&1 \
    || { tail -30 "$bld.configure.log"; die "LAMMPS ($fl) configuration failed (log: $bld.configure.log)"; }
  say "building LAMMPS ($fl) with $jobs jobs (a few minutes; log: $bld.build.log)"
  cmake --build "$bld" -j "$jobs" >"$bld.build.log" 2>&1 \
    || { tail -30 "$bld.build.log"; die "LAMMPS ($fl) build failed (log: $bld.build.log)"; }
  touch "$bld/.done"
  say "LAMMPS ($fl) built: $bld/lmp (used from its build folder, which knows where liblammps is)"
}

build_plugin() {  # $1 flavour $2 source dir
  local fl=$1 src=$2 out="$here/build-$1" lmp="$cache/build-$1/lmp"
  say "building wetaggplugin.so against LAMMPS ($fl) in $out"
  cmake -S "$here" -B "$out" -DCMAKE_BUILD_TYPE=Release -DLAMMPS_SOURCE_DIR="$src" \
    -DLAMMPS_BINARY_DIR="$cache/build-$fl" -DLAMMPS_EXECUTABLE="$lmp" >"$out.configure.log" 2>&1 \
    || { tail -30 "$out.configure.log"; die "plugin configuration failed"; }
  cmake --build "$out" -j "$jobs" 2>&1 | tail -n 3
  [ "${PIPESTATUS[0]}" = 0 ] || die "plugin build failed"
  # a stable name for scripts: build/ points at the default (stable) flavour
  [ "$fl" = stable ] && ln -sfn "build-$fl" "$here/build"
  say "plugin: $out/wetaggplugin.so ; LAMMPS: $lmp"
}

case "$which" in stable|newest) flavours=("$which") ;; all) flavours=(stable newest) ;;
  *) die "unknown flavour '$which' (use stable, newest or all)" ;; esac

install_packages
mkdir -p "$cache"
for fl in "${flavours[@]}"; do
  src=$(fetch_source "$fl")
  build_lammps "$fl" "$src"
  [ -f "$here/CMakeLists.txt" ] && build_plugin "$fl" "$src"
done
say "done"
