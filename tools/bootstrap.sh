#!/usr/bin/env bash
# Sets up everything WETAGG needs on a Debian 12 machine and builds the plugin.
#
#   tools/bootstrap.sh [stable|newest|all]     (default: stable)
#   tools/bootstrap.sh source stable|newest    (only fetch and unpack the LAMMPS source)
#
# 1. installs the Debian packages the build needs (apt-get, as root);
# 2. adds a deb-src entry derived from the machine's own apt sources (no address is
#    written in this repository) and fetches the pinned LAMMPS source package; when the
#    archive no longer has the pinned version (unstable moves on), it falls back to the
#    suite's current version and says so in a WARNING line;
# 3. builds stock, unmodified LAMMPS with PLUGIN, GRANULAR, MPI and shared libs into a
#    cache outside the clone (WETAGG_CACHE, default ~/.cache/wetagg), so that a second
#    run takes seconds; a cached build made with other settings is rebuilt;
# 4. builds wetaggplugin.so against that tree into build-<flavour>/ of the clone.
# Idempotent: every step checks whether its result already exists.
#
# LAMMPS 29 Sep 2021 is built without LAMMPS_EXCEPTIONS: with them, an error that one
# rank detects ends in main()'s MPI_Abort before the buffered screen and log are written,
# so batch runs lose the ERROR line; without them Error::one flushes both first. The
# exceptions only serve programs that drive LAMMPS through its library interface and
# want to recover from an error; nothing in WETAGG does. (Newer LAMMPS always has them
# and flushes before aborting.)
set -euo pipefail

here=$(cd "$(dirname "$0")/.." && pwd)
cache=${WETAGG_CACHE:-$HOME/.cache/wetagg}
jobs=${WETAGG_JOBS:-$(nproc)}
which=${1:-stable}
only_source=0
if [ "$which" = source ]; then only_source=1; which=${2:-}; fi

# Pinned LAMMPS source packages: Debian 12's own, and the newest in Debian unstable.
# WETAGG_PIN_<FLAVOUR> overrides a pin (the fallback test pins a version that is gone).
declare -A SUITE=([stable]=bookworm [newest]=unstable)
declare -A SRCVER=([stable]=${WETAGG_PIN_STABLE:-20220106.git7586adbb6a+ds1-2}
                   [newest]=${WETAGG_PIN_NEWEST:-20260704+dfsg-2})
# stock LAMMPS build settings per flavour (see above for exceptions)
common_flags="-DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=on -DBUILD_MPI=on -DBUILD_OMP=off
  -DPKG_PLUGIN=on -DPKG_GRANULAR=on -DLAMMPS_SIZES=smallbig -DBUILD_TOOLS=off -DBUILD_DOC=off
  -DWITH_JPEG=off -DWITH_PNG=off -DWITH_FFMPEG=off -DWITH_GZIP=on"
declare -A FLAGS=([stable]="$common_flags -DLAMMPS_EXCEPTIONS=off" [newest]="$common_flags")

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
  local list=${WETAGG_DEB_SRC_LIST:-/etc/apt/sources.list.d/wetagg-src.sources} uri=""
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

# Downloads the upstream tarball of lammps=$1 into the current folder; succeeds if a
# tarball is there (the .dsc may already be gone from the archive while the tarball is not).
download_orig() {
  apt-get source --download-only -qq "lammps=$1" >&2 || true
  ls lammps_*.orig.tar.* >/dev/null 2>&1
}

# The version of the lammps source package in suite $1's index, as apt last read it
# (`apt-get source lammps/SUITE` does not work for a suite with deb-src entries only).
suite_version() {
  local f
  for f in $(apt-get indextargets --format '$(FILENAME)' "Created-By: Sources" "Suite: $1"); do
    [ -f "$f" ] || continue
    /usr/lib/apt/apt-helper cat-file "$f" | awk '/^Package: /{p=($2=="lammps")} p && /^Version: /{print $2; exit}'
  done | head -n1
}

fetch_source() {  # $1 flavour -> prints source dir
  # The upstream tarball inside the Debian source package is unmodified LAMMPS; we
  # unpack it ourselves rather than with dpkg-source, so no Debian patch is applied
  # (and a suite whose .dsc is missing from the archive still works).
  local fl=$1 dir="$cache/src-$1" pin=${SRCVER[$1]} suite=${SUITE[$1]}
  if [ -f "$dir/.done" ]; then
    say "LAMMPS source ($fl): cached in $dir (lammps=$(cat "$dir/.version" 2>/dev/null || echo "$pin"))" >&2
    echo "$dir/lammps"; return
  fi
  add_deb_src >&2
  mkdir -p "$dir"
  local orig; orig=$(ls "$dir"/lammps_*.orig.tar.* 2>/dev/null | head -n1 || true)
  if [ -z "$orig" ]; then
    say "fetching LAMMPS source package lammps=$pin ($suite)" >&2
    if ! (cd "$dir" && download_orig "$pin"); then
      sudo_ apt-get update -qq >&2 || true    # the index may predate the pin's removal
      local current; current=$(suite_version "$suite")
      say "WARNING: the pinned lammps=$pin is no longer in the archive; falling back to" \
          "the current LAMMPS source package of $suite (${current:-none found})" >&2
      [ -n "$current" ] && (cd "$dir" && download_orig "$current") \
        || die "could not download lammps=$pin nor the current lammps of $suite"
    fi
    orig=$(ls "$dir"/lammps_*.orig.tar.* | head -n1)
  fi
  local version; version=$(basename "$orig" | sed -E 's/^lammps_(.*)\.orig\.tar\..*$/\1/')
  case "$pin" in "$version"-*|"$version") ;;
    *) say "WARNING: using LAMMPS source lammps=$version for '$fl' instead of the pinned $pin;" \
           "the plugin is built and tested against it (tools/bootstrap.sh SRCVER pins it)" >&2 ;;
  esac
  say "unpacking $(basename "$orig")" >&2
  rm -rf "$dir/unpack"; mkdir -p "$dir/unpack"
  tar -xf "$orig" -C "$dir/unpack"
  local top="$dir/unpack"    # some tarballs have a top-level folder, some do not
  [ -f "$top/src/version.h" ] || top=$(find "$dir/unpack" -maxdepth 1 -mindepth 1 -type d | head -n1)
  [ -f "$top/src/version.h" ] || die "source package unpacked without src/version.h"
  ln -sfn "$top" "$dir/lammps"
  echo "$version" >"$dir/.version"
  touch "$dir/.done"
  echo "$dir/lammps"
}

build_lammps() {  # $1 flavour $2 source dir
  local fl=$1 src=$2 bld="$cache/build-$1"
  local stamp; stamp="$(readlink -f "$src") ${FLAGS[$fl]}"
  if [ -x "$bld/lmp" ] && [ -f "$bld/.done" ] && [ "$(cat "$bld/.done")" = "$stamp" ]; then
    say "LAMMPS ($fl): cached in $bld"; return
  fi
  if [ -d "$bld" ]; then say "LAMMPS ($fl): cached build has other settings or source; rebuilding"; rm -rf "$bld"; fi
  say "configuring stock LAMMPS ($fl, $(sed -n 's/.*LAMMPS_VERSION "\(.*\)".*/\1/p' "$src/src/version.h"))" \
      "with PLUGIN GRANULAR MPI shared"
  # shellcheck disable=SC2086  # the flags are words
  cmake -S "$src/cmake" -B "$bld" ${FLAGS[$fl]} -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" -Wno-dev \
    >"$bld.configure.log" 2>&1 \
    || { tail -30 "$bld.configure.log"; die "LAMMPS ($fl) configuration failed (log: $bld.configure.log)"; }
  say "building LAMMPS ($fl) with $jobs jobs (a few minutes; log: $bld.build.log)"
  cmake --build "$bld" -j "$jobs" >"$bld.build.log" 2>&1 \
    || { tail -30 "$bld.build.log"; die "LAMMPS ($fl) build failed (log: $bld.build.log)"; }
  echo "$stamp" >"$bld/.done"
  say "LAMMPS ($fl) built: $bld/lmp (used from its build folder, which knows where liblammps is)"
}

build_plugin() {  # $1 flavour $2 source dir
  local fl=$1 src=$2 out="$here/build-$1" lmp="$cache/build-$1/lmp"
  say "building wetaggplugin.so against LAMMPS ($fl) in $out"
  cmake -S "$here" -B "$out" -DCMAKE_BUILD_TYPE=Release -DLAMMPS_SOURCE_DIR="$src" \
    -DLAMMPS_BINARY_DIR="$cache/build-$fl" -DLAMMPS_EXECUTABLE="$lmp" >"$out.configure.log" 2>&1 \
    || { tail -30 "$out.configure.log"; die "plugin configuration failed"; }
  cmake --build "$out" -j "$jobs" >"$out.build.log" 2>&1 || {
    tail -n 30 "$out.build.log"
    die "plugin build failed against LAMMPS ($fl) $(cat "$cache/src-$fl/.version" 2>/dev/null)" \
        "(pinned: ${SRCVER[$fl]}; log: $out.build.log). If that is not the pinned version, the" \
        "LAMMPS API changed in it: handle the difference in src/wetagg_compat.h"; }
  tail -n 1 "$out.build.log"
  # a stable name for scripts: build/ points at the default (stable) flavour
  [ "$fl" = stable ] && ln -sfn "build-$fl" "$here/build"
  say "plugin: $out/wetaggplugin.so ; LAMMPS: $lmp"
}

case "$which" in stable|newest) flavours=("$which") ;; all) flavours=(stable newest) ;;
  *) die "unknown flavour '$which' (use stable, newest or all)" ;; esac

if [ "$only_source" = 1 ]; then
  mkdir -p "$cache"
  for fl in "${flavours[@]}"; do fetch_source "$fl"; done
  exit 0
fi

install_packages
mkdir -p "$cache"
for fl in "${flavours[@]}"; do
  src=$(fetch_source "$fl")
  build_lammps "$fl" "$src"
  [ -f "$here/CMakeLists.txt" ] && build_plugin "$fl" "$src"
done
say "done"
