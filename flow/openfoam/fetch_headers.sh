#!/usr/bin/env bash
# OpenFOAM v1912 headers for building fracpipeDarcyFoam (DESIGN.md 5 and 8).
#
# Debian's openfoam binary package ships no headers; Debian's source package of the same
# version has them. This script, only when the cache is not complete yet:
#   1. copies the system's own /etc/apt/sources.list.d/debian.sources into a private apt
#      directory with `Types: deb` changed to `Types: deb-src` (no host is written by us:
#      the copied file is the system's own), so the system apt configuration is untouched;
#   2. `apt-get update` and `apt-get source --download-only openfoam=<installed version>`
#      against that private directory only (~45 MB);
#   3. unpacks with dpkg-source (dpkg-dev) into the cache;
#   4. builds the lnInclude folders wmake would (wmakeLnInclude: a flat folder of symlinks
#      to every .H/.C/.h/.c/.hxx/.cxx of the library's tree) for the libraries we compile
#      against.
# The cache lives outside the checkout: ${FRACPIPE_OPENFOAM_SRC:-${XDG_CACHE_HOME:-$HOME/.cache}/fracpipe/openfoam-src}.
# Layout: apt/ (private apt state), download/ (the .dsc and tarballs), tree/ (the source,
# tree/src/OpenFOAM/lnInclude ...), and the stamp file .complete written last.
# Idempotent: with the stamp present it only checks and exits in well under a second.
set -euo pipefail

ROOT="${FRACPIPE_OPENFOAM_SRC:-${XDG_CACHE_HOME:-$HOME/.cache}/fracpipe/openfoam-src}"
STAMP="$ROOT/.complete"
LIBS=(OpenFOAM OSspecific/POSIX finiteVolume meshTools fvOptions sampling)

installed_version() {
  dpkg-query -W -f='${source:Version}' openfoam 2>/dev/null || true
}

version="$(installed_version)"
if [ -z "$version" ]; then
  echo "fetch_headers: Debian package openfoam is not installed (setup.sh installs it)" >&2
  exit 1
fi

if [ -f "$STAMP" ] && [ "$(cat "$STAMP")" = "$version" ]; then
  ok=1
  for lib in "${LIBS[@]}"; do
    [ -d "$ROOT/tree/src/$lib/lnInclude" ] || ok=0
  done
  if ((ok)); then
    echo "fetch_headers: OpenFOAM $version headers present in $ROOT"
    exit 0
  fi
fi

SYSTEM_SOURCES=/etc/apt/sources.list.d/debian.sources
if [ ! -f "$SYSTEM_SOURCES" ]; then
  echo "fetch_headers: $SYSTEM_SOURCES not found: cannot derive a deb-src entry" >&2
  exit 1
fi
command -v dpkg-source >/dev/null || {
  echo "fetch_headers: dpkg-source missing: install Debian's dpkg-dev (setup.sh does)" >&2
  exit 1
}

mkdir -p "$ROOT"
rm -f "$STAMP"
APT="$ROOT/apt"
mkdir -p "$APT/sources.list.d" "$APT/lists/partial" "$APT/cache/archives/partial" "$ROOT/download"
# The system's own entry, as a source twin.
sed -e 's/^Types:[[:space:]]*deb[[:space:]]*$/Types: deb-src/' "$SYSTEM_SOURCES" \
  >"$APT/sources.list.d/debian.sources"
: >"$APT/sources.list"

APT_OPTS=(
  -o "Dir::Etc::sourcelist=$APT/sources.list"
  -o "Dir::Etc::sourceparts=$APT/sources.list.d"
  -o "Dir::State::Lists=$APT/lists"
  -o "Dir::Cache=$APT/cache"
  -o "APT::Sandbox::User=root"
  -o "Debug::NoLocking=1"
)

echo "fetch_headers: downloading Debian's source package openfoam=$version (~45 MB)"
apt-get "${APT_OPTS[@]}" -qq update
if ! ls "$ROOT/download"/openfoam_*.dsc >/dev/null 2>&1; then
  (cd "$ROOT/download" && apt-get "${APT_OPTS[@]}" -qq source --download-only "openfoam=$version")
fi
dsc="$(ls "$ROOT/download"/openfoam_*.dsc | head -n1)"

echo "fetch_headers: unpacking into $ROOT/tree"
rm -rf "$ROOT/tree" "$ROOT/tree.partial"
dpkg-source --no-check -x "$dsc" "$ROOT/tree.partial" >/dev/null
mv "$ROOT/tree.partial" "$ROOT/tree"

# wmakeLnInclude: every source and header below the library folder, except those in
# lnInclude/, Make/, config/, noLink/ and hidden folders, linked flat into lnInclude/.
for lib in "${LIBS[@]}"; do
  dir="$ROOT/tree/src/$lib"
  [ -d "$dir" ] || { echo "fetch_headers: $dir missing in the source package" >&2; exit 1; }
  rm -rf "$dir/lnInclude"
  mkdir -p "$dir/lnInclude"
  (
    cd "$dir"
    find . \( -name lnInclude -o -name Make -o -name config -o -name noLink -o -name '.*' -a ! -name . \) -prune \
      -o -type f \( -name '*.[CHch]' -o -name '*.cc' -o -name '*.hh' -o -name '*.[ch]xx' -o -name '*.[ch]pp' -o -name '*.type' \) -print |
      while IFS= read -r f; do
        ln -sf "../${f#./}" "lnInclude/$(basename "$f")"
      done
  )
  echo "fetch_headers: $lib/lnInclude: $(ls "$dir/lnInclude" | wc -l) files"
done
echo "$version" >"$STAMP"
echo "fetch_headers: OpenFOAM $version headers ready in $ROOT"
