#!/usr/bin/env bash
# Compiles the Fortran binding (hfdem.f90), the VUMAT shim (vumat_hfdem.f90)
# and the driver (vumat_driver.f90) with gfortran against libhfdem_capi.a,
# then runs the driver on tests/reference/capi_histories.tsv, and the
# strengths driver (strengths_driver.f90) on tests/reference/capi_strengths.tsv.
# Each prints "N passed, N failed"; the script exits non-zero on any mismatch.
#
# Needs gfortran (Debian: apt-get install -y gfortran) and cargo. Honours
# CARGO_TARGET_DIR and FC; the build goes to $CARGO_TARGET_DIR/fortran.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
target="${CARGO_TARGET_DIR:-$root/target}"
fc="${FC:-gfortran}"
if ! command -v "$fc" >/dev/null; then
  echo "run-test.sh: $fc not found (apt-get install -y gfortran)" >&2
  exit 1
fi
cargo build --quiet --release -p hfdem-capi --manifest-path "$root/Cargo.toml"
lib="$target/release/libhfdem_capi.a"
out="$target/fortran"
mkdir -p "$out"
flags=(-std=f2018 -Wall -Wno-unused-dummy-argument -Werror -O2 -ffp-contract=off -J "$out")
"$fc" "${flags[@]}" -c "$here/hfdem.f90" -o "$out/hfdem.o"
"$fc" "${flags[@]}" -c "$here/vumat_hfdem.f90" -o "$out/vumat_hfdem.o"
"$fc" "${flags[@]}" -c "$here/vumat_driver.f90" -o "$out/vumat_driver.o"
"$fc" "$out/vumat_driver.o" "$out/vumat_hfdem.o" "$out/hfdem.o" "$lib" -lpthread -ldl -lm -o "$out/vumat_driver"
"$fc" "${flags[@]}" -c "$here/strengths_driver.f90" -o "$out/strengths_driver.o"
"$fc" "$out/strengths_driver.o" "$out/hfdem.o" "$lib" -lpthread -ldl -lm -o "$out/strengths_driver"
"$out/vumat_driver" "$root/tests/reference/capi_histories.tsv"
"$out/strengths_driver" "$root/tests/reference/capi_strengths.tsv"
