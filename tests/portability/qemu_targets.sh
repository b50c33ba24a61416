#!/bin/sh
# The built phong on emulated processors (issue 15, section 4): qemu-x86_64 runs the same binary as an
# AVX2 processor without AVX-512 (-cpu max), an SSE4.2 one (Nehalem) and a baseline x86-64 (qemu64). On
# each, `phong --version` must name the target the dispatch should choose, and the images must equal, byte
# for byte, those this machine draws natively with that target forced (--simd): the dispatched code and
# its arithmetic do not depend on the processor it runs on. Usage: qemu_targets.sh PHONG SCENE OUTDIR
set -eu
phong=$1 scene=$2 out=$3
command -v qemu-x86_64 >/dev/null || { echo "qemu-x86_64 not found (Debian package qemu-user; make deps installs it)"; exit 1; }
mkdir -p "$out"
status=0
for pair in max:avx2 Nehalem:sse4 qemu64:scalar; do
  cpu=${pair%%:*} want=${pair#*:}
  got=$(qemu-x86_64 -cpu "$cpu" "$phong" --version | sed -n 's/^simd: \([a-z0-9]*\).*/\1/p')
  if [ "$got" != "$want" ]; then
    echo "FAIL -cpu $cpu: phong chose '$got', expected '$want'"; status=1; continue
  fi
  if ! "$phong" --simd "$want" --version >/dev/null 2>&1; then
    echo "this machine does not run $want natively: -cpu $cpu chose it correctly, images not compared"; continue
  fi
  for input in demo "$scene"; do
    name=$(basename "$input" .json)
    if [ "$input" = demo ]; then
      qemu-x86_64 -cpu "$cpu" "$phong" demo -o "$out/$name.$cpu.png" >/dev/null
      "$phong" demo --simd "$want" -o "$out/$name.native-$want.png" >/dev/null
    else
      qemu-x86_64 -cpu "$cpu" "$phong" render "$input" -o "$out/$name.$cpu.png" >/dev/null
      "$phong" render "$input" --simd "$want" -o "$out/$name.native-$want.png" >/dev/null
    fi
    if cmp -s "$out/$name.$cpu.png" "$out/$name.native-$want.png"; then
      echo "ok   -cpu $cpu ($want): $name identical to the native $want image"
    else
      echo "FAIL -cpu $cpu ($want): $name differs from the native $want image ($out)"; status=1
    fi
  done
done
exit $status
