#!/usr/bin/env bash
# Superquadric-enabled LIGGGHTS 3.8.0 host, built from Debian's own source package.
#
#   hosts/liggghts-sq/build.sh [--prefix DIR] [--work DIR] [--jobs N]
#
# Phases (each skipped when already done; the time of each is printed):
#   1 sources   deb-src entry for Debian bookworm main (if none), apt-get source --download-only
#   2 unpack    liggghts_3.8.0+repack1.orig.tar.xz (sha256 checked against the .dsc)
#   3 patch     hosts/liggghts-sq/patches/*.patch (GCC 12 fixes)
#   4 machine   src/MAKE/Makefile.sqibd from Makefile.mpi: superquadric flags, VTK 9 of this machine
#   5 build     make -j N sqibd                      -> src/lmp_sqibd
#   6 shlib     make makeshlib; make -f Makefile.shlib sqibd -> src/liblmp_sqibd.so (same objects)
#   7 install   PREFIX/include/liggghts-sq/*.h, PREFIX/lib/libliggghts_sq.so (soname libliggghts_sq.so),
#               PREFIX/bin/lmp_sqibd, PREFIX/share/liggghts-sq/defines.txt
# Nothing is installed under Debian's names: /usr/include/liggghts and libliggghts.so stay untouched.
# Defaults: work dir build-sqhost/src, prefix build-sqhost/prefix (both under the repository root,
# git-ignored). Environment: SQHOST_PREFIX, SQHOST_WORK, SQHOST_JOBS.
# A prefix with PREFIX/share/liggghts-sq/build-key equal to the hash of this script and the patches,
# and no work tree, is taken as done (for a CI cache of the prefix). To rebuild from scratch after
# changing a patch, delete the work dir (build-sqhost/src).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
prefix=${SQHOST_PREFIX:-$root/build-sqhost/prefix}
work=${SQHOST_WORK:-$root/build-sqhost/src}
jobs=${SQHOST_JOBS:-2}
while [[ $# -gt 0 ]]; do
  case $1 in
    --prefix) prefix=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    -h|--help) sed -n 2,20p "$0"; exit 0 ;;
    *) echo "build.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
mkdir -p "$work" "$prefix"
prefix=$(cd "$prefix" && pwd)
work=$(cd "$work" && pwd)

machine=sqibd
orig=liggghts_3.8.0+repack1.orig.tar.xz
tree=$work/LIGGGHTS-PUBLIC-3.8.0
defines="-DLAMMPS_GZIP -DLAMMPS_VTK -DSUPERQUADRIC_ACTIVE_FLAG -DNONSPHERICAL_ACTIVE_FLAG"
t_all=$(date +%s)
# Key of this recipe: a prefix installed by the same script and patches is complete on its own,
# so a CI cache of PREFIX alone (without the work dir) skips every phase.
key=$(cat "$here/build.sh" "$here"/patches/*.patch | sha256sum | cut -c1-16)
keyfile=$prefix/share/liggghts-sq/build-key
if [[ -f $keyfile && $(cat "$keyfile") == "$key" && -f $prefix/lib/libliggghts_sq.so \
      && ! -d $tree ]]; then
  echo "[sqhost] $prefix is up to date (recipe $key), nothing to do"
  exit 0
fi

phase() {  # phase NAME DONE-TEST FUNCTION
  local name=$1 done_test=$2 fn=$3 t0
  if eval "$done_test"; then echo "[sqhost] $name: already done, skipped"; return; fi
  t0=$(date +%s)
  echo "[sqhost] $name ..."
  "$fn"
  echo "[sqhost] $name: $(( $(date +%s) - t0 )) s"
}

have_deb_src() {
  grep -rqsE '^(deb-src|Types:.*deb-src)' /etc/apt/sources.list /etc/apt/sources.list.d/
}

do_sources() {
  local list=/etc/apt/sources.list.d/ibd-debian-src.sources
  if ! have_deb_src; then
    # Same archive and keyring as the deb entries of this machine (deb822 debian.sources).
    local uri=http://deb.debian.org/debian key=/usr/share/keyrings/debian-archive-keyring.gpg
    cat > "$list" <<EOF
# added by liggghts-ibd hosts/liggghts-sq/build.sh: Debian source packages (bookworm main)
Types: deb-src
URIs: $uri
Suites: bookworm
Components: main
Signed-By: $key
EOF
    echo "[sqhost] wrote $list"
  fi
  if ! apt-cache showsrc liggghts 2>/dev/null | grep -q '^Package: liggghts'; then
    apt-get update -qq
  fi
  # The Debian diff tarball has been missing on the mirror (404); only the upstream tarball is
  # needed, so a failed fetch of the rest is not fatal as long as the .orig.tar.xz arrived.
  (cd "$work" && apt-get source --download-only liggghts) || true
  [[ -f $work/$orig ]] || { echo "build.sh: $orig was not downloaded" >&2; exit 1; }
  local dsc sum
  dsc=$(ls "$work"/liggghts_3.8.0+repack1-*.dsc | head -1)
  sum=$(awk -v f="$orig" '/^Checksums-Sha256:/{s=1;next} /^[^ ]/{s=0} s && $3==f {print $1}' "$dsc")
  echo "$sum  $work/$orig" | sha256sum -c --quiet
}

do_unpack() { tar -C "$work" -xf "$work/$orig"; }

do_patch() {
  local p
  for p in "$here"/patches/*.patch; do
    if patch -d "$tree" -p1 -R --dry-run --quiet < "$p" > /dev/null 2>&1; then
      echo "[sqhost]   $(basename "$p") already applied"; continue
    fi
    patch -d "$tree" -p1 --forward --quiet < "$p"
    echo "[sqhost]   applied $(basename "$p")"
  done
  touch "$tree/.sqhost-patched"
}

vtk_inc() { ls -d /usr/include/vtk-9.* 2>/dev/null | sort -V | tail -1; }

do_machine() {
  local inc ver libs="" l
  inc=$(vtk_inc)
  [[ -n $inc ]] || { echo "build.sh: no /usr/include/vtk-9.* (apt-get install libvtk9-dev)" >&2; exit 1; }
  ver=${inc##*/vtk-}
  for l in CommonCore IOCore IOXML IOLegacy CommonDataModel IOParallel ParallelCore ParallelMPI \
           IOImage CommonExecutionModel FiltersCore IOParallelXML; do
    libs+=" -lvtk$l-$ver"
  done
  sed -e "1s|.*|# sqibd = mpic++, superquadric + nonspherical, VTK $ver (liggghts-ibd hosts/liggghts-sq)|" \
      -e "s|^LMP_INC =.*|LMP_INC =\t$defines|" \
      -e "s|^VTK_INC =.*|VTK_INC =\t-I$inc|" \
      -e "s|^VTK_PATH =.*|VTK_PATH =|" \
      -e "s|^VTK_LIB =.*|VTK_LIB =\t$libs|" \
      -e "s|^SHLIBFLAGS =.*|SHLIBFLAGS =\t-shared -Wl,-soname,libliggghts_sq.so|" \
      "$tree/src/MAKE/Makefile.mpi" > "$tree/src/MAKE/Makefile.$machine"
  grep -E '^(LMP_INC|VTK_INC|VTK_LIB|SHLIBFLAGS)' "$tree/src/MAKE/Makefile.$machine"
}

do_build() { make -C "$tree/src" -j"$jobs" $machine > "$work/make-$machine.log" 2>&1 \
               || { tail -40 "$work/make-$machine.log"; exit 1; }; }

do_shlib() {
  make -C "$tree/src" makeshlib > "$work/make-shlib.log" 2>&1
  # Reuses the objects of phase 5 (Obj_sqibd, compiled with -fPIC): only the link runs.
  make -C "$tree/src" -f Makefile.shlib -j"$jobs" $machine >> "$work/make-shlib.log" 2>&1 \
    || { tail -40 "$work/make-shlib.log"; exit 1; }
}

do_install() {
  local inc=$prefix/include/liggghts-sq
  rm -rf "$inc"
  mkdir -p "$inc" "$prefix/lib" "$prefix/bin" "$prefix/share/liggghts-sq"
  cp -p "$tree"/src/*.h "$inc/"
  install -m 755 "$tree/src/liblmp_$machine.so" "$prefix/lib/libliggghts_sq.so"
  install -m 755 "$tree/src/lmp_$machine" "$prefix/bin/lmp_$machine"
  echo "$defines" > "$prefix/share/liggghts-sq/defines.txt"
  echo "-I$(vtk_inc)" > "$prefix/share/liggghts-sq/vtk_include.txt"
  echo "$key" > "$keyfile"
  echo "[sqhost]   $prefix/lib/libliggghts_sq.so, $prefix/include/liggghts-sq ($(ls "$inc" | wc -l) headers)"
}

phase "1 sources" "[[ -f '$work/$orig' ]]" do_sources
phase "2 unpack"  "[[ -f '$tree/src/lammps.h' ]]" do_unpack
phase "3 patch"   "[[ -f '$tree/.sqhost-patched' ]]" do_patch
phase "4 machine" "[[ -f '$tree/src/MAKE/Makefile.$machine' ]]" do_machine
phase "5 build"   "[[ -x '$tree/src/lmp_$machine' ]]" do_build
phase "6 shlib"   "[[ -f '$tree/src/liblmp_$machine.so' ]]" do_shlib
phase "7 install" "[[ -f '$prefix/lib/libliggghts_sq.so' && '$prefix/lib/libliggghts_sq.so' -nt '$tree/src/liblmp_$machine.so' && \$(cat '$keyfile' 2>/dev/null) == '$key' ]]" do_install
echo "[sqhost] total: $(( $(date +%s) - t_all )) s; prefix $prefix"
